// Tracing one ridge on the exact surface: a second-order predictor along the ridge tangent
// n x grad_S phi (predict_on_surface), corrector by Newton steps on phi along grad_S phi, each
// point projected onto f = iso. The step adapts to the ridge's turning; the trace ends where the
// ridge closes, reaches an umbilic, the domain boundary or another ridge, or where it degenerates.
#pragma once

#include <optional>
#include <vector>

#include "ridges/extract/ridge_jet.hpp"
#include "ridges/extract/segment_index.hpp"
#include "ridges/point_grid.hpp"
#include "ridges/run_control.hpp"

namespace ridges {

struct TraceSettings {
  Curvature curvature = Curvature::Max;
  double diagonal = 1;
  double max_step = 0.01, min_step = 1e-5;
  double max_turn = 0.03;          // radians per step
  double tolerance = 1e-6;         // on the residual (distance / diagonal)
  double umbilic_radius = 0.02;    // snap to an umbilic closer than this
  double junction_radius = 0.001;  // another ridge closer than this ends the trace
  double flat_curvature = 0;       // |k1|, |k2| both below this: flat, the trace ends
  int max_points = 200000;
};

// The umbilics a trace can end at, with a grid of their positions (cell = the snapping radius).
class UmbilicSet {
 public:
  UmbilicSet(const std::vector<Umbilic>& umbilics, double radius);
  const std::vector<Umbilic>& all() const { return umbilics_; }
  // Calls f(umbilic) for each umbilic within `radius` (<= the set's radius) of p.
  template <typename F>
  void for_each_within(Vec3 p, double radius, F&& f) const {
    grid_.for_each_within(p, radius, [&](int id, Vec3) { f(umbilics_[id]); });
  }

 private:
  const std::vector<Umbilic>& umbilics_;
  PointGrid grid_;
};

// Where a curve on the surface through p, with unit tangent T there, is after arc length h, to
// second order: it bends toward the normal by the normal curvature along T (m.normal points where
// the surface curves for k > 0) and within the surface, toward n x T, by its geodesic curvature.
// With a first-order guess (p + h T) the corrector started h^2 away, not h^3, and needed an
// extra Newton step per ridge point (3.1-3.5 jet evaluations per call on average, now 2.2-3.2).
Vec3 predict_on_surface(const MongeJet& m, Vec3 p, Vec3 T, double geodesic_curvature, double h);

// A curve's turning within the surface per length, from its unit tangents a and b a step
// `length` apart: the angle from a to b about the normal n, over the length.
double geodesic_turning(Vec3 a, Vec3 b, Vec3 n, double length);

class RidgeTracer {
 public:
  RidgeTracer(const Surface& s, const TraceSettings& settings, const UmbilicSet& umbilics,
              const SegmentIndex& traced, const RunControl& control = {});

  // Newton on phi from a point near the ridge; empty if it does not converge nearby.
  std::optional<RidgeJet> correct(Vec3 start, Vec3 orient) const;

  // Both ways from a ridge point; or, from an umbilic, one way along `direction`, the ridge then
  // starting at the umbilic. Fills points, k1, k2, residual and P; classify_ridges (in
  // classification.hpp) adds the classes and measures.
  Ridge trace(const RidgeJet& seed, Vec3 direction, const Umbilic* from = nullptr) const;

 private:
  struct Half {
    std::vector<RidgeJet> points;  // after the start
    EndReason end = EndReason::Limit;
    bool closed = false;
    const Umbilic* umbilic = nullptr;  // reached at the end
  };
  Half trace_half(const RidgeJet& start, Vec3 direction, bool may_close, const Umbilic* from) const;
  Vec3 tangent(const RidgeJet& r, Vec3 previous) const;

  const Surface& s_;
  TraceSettings o_;
  const UmbilicSet& umbilics_;
  const SegmentIndex& traced_;
  RunControl control_;
  Box domain_;
};

}  // namespace ridges
