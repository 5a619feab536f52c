// The umbilic stage: the candidate umbilics the seed loops found become classified umbilics
// (merged, index, kind, ridge count) with the seeds of the ridges that leave each of them.
#pragma once

#include <functional>

#include <vector>

#include "ridges/extract/extraction_result.hpp"
#include "ridges/extract/ridge_jet.hpp"
#include "ridges/extract/ridge_tracer.hpp"
#include "ridges/run_control.hpp"
#include "ridges/surface/surface.hpp"

namespace ridges {

struct UmbilicOptions {
  double merge_radius = 0;    // candidates closer than this are one umbilic
  double radius = 0.02;       // ridges leave through a circle of this radius (= snapping radius)
  double flat_curvature = 0;  // absolute: umbilics with |k| below it are flat-part noise
  bool curvature[2] = {true, true};  // whose ridge seeds to make: max, min
  TraceSettings trace;  // how the seeds are corrected onto their ridge (curvature set per ray)
};

// Where one ridge leaves an umbilic: a corrected ridge point on the circle and the way out.
struct UmbilicRaySeed {
  Curvature curvature;
  RidgeJet jet;
  Vec3 direction;       // from the umbilic outward
  std::size_t umbilic;  // index into UmbilicStageResult::umbilics
};

struct UmbilicStageResult {
  std::vector<Umbilic> umbilics;     // in the candidates' order
  std::vector<UmbilicRaySeed> rays;  // grouped by umbilic, in umbilic order
};

UmbilicStageResult find_umbilics(const Surface& s, const std::vector<Vec3>& candidates,
                                 const UmbilicOptions& options, const RunControl& control);

// The umbilics `keep` accepts and their rays, renumbered (the ones the tracer is to end ridges
// at and start them from).
UmbilicStageResult umbilics_where(const UmbilicStageResult& all,
                                  const std::function<bool(const Umbilic&)>& keep);

}  // namespace ridges
