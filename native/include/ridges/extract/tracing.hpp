// The tracing stage: every seed becomes a ridge unless an earlier ridge already passes through
// it. Seeds are taken in a fixed order (rays out of umbilics, then critical points of k_i, then
// phi crossings), so the result does not depend on the thread count. Max and min ridges are
// independent and traced side by side. A seed whose own point confidence is far below the
// user's filter starts no ridge (on noisy meshes most ridges are such, and tracing them was most
// of the tracing time); its ridge is still traced from any seed on it that stands out more.
#pragma once

#include <vector>

#include "ridges/extract/confidence.hpp"
#include "ridges/extract/ridge_tracer.hpp"
#include "ridges/extract/seeds.hpp"
#include "ridges/extract/umbilics.hpp"
#include "ridges/run_control.hpp"

namespace ridges {

struct TracingOptions {
  TraceSettings trace;               // curvature is set per traced curvature
  bool curvature[2] = {true, true};  // trace max, min
  double seed_spacing = 0;           // of the seed sampling (a crossing seed's bracket scale)
  ConfidenceModel confidence;        // of the surface's field
  double skip_seeds_below = 0;       // point confidence a seed needs to start a ridge (0: any)
};

struct TracingResult {
  std::vector<Ridge> ridges[2];  // max, min; points, k1, k2, residual and P (not yet classified)
  long long dropped = 0;         // seeds on an already traced ridge, or that did not converge
  long long critical_points = 0, crossings = 0;  // seeds of each kind taken
  long long skipped = 0;  // seeds below TracingOptions::skip_seeds_below (not in `dropped`)
};

TracingResult trace_ridges(const Surface& s, const SeedSet& seeds,
                           const UmbilicStageResult& umbilics, const TracingOptions& options,
                           const RunControl& control);

}  // namespace ridges
