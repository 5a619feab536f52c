#include "ridges/extract/tracing.hpp"

#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>

#include "ridges/extract/seed_refinement.hpp"

namespace ridges {

TracingResult trace_ridges(const Surface& s, const SeedSet& seeds,
                           const UmbilicStageResult& umbilics, const TracingOptions& o,
                           const RunControl& control) {
  TracingResult out;
  const std::vector<UmbilicRaySeed>& rays = umbilics.rays;
  const double max_step = o.trace.max_step, umbilic_radius = o.trace.umbilic_radius;
  const UmbilicSet umbilic_set(umbilics.umbilics, umbilic_radius);
  long long dropped[2] = {0, 0}, critical[2] = {0, 0}, crossing[2] = {0, 0}, skipped[2] = {0, 0};
  // Progress counts seeds taken, over all curvatures traced.
  std::size_t seeds_total = 0;
  for (int c = 0; c < 2; ++c)
    if (o.curvature[c]) seeds_total += rays.size() + seeds.critical_points.size();
  if (o.curvature[0] || o.curvature[1]) seeds_total += seeds.crossings.size();
  std::atomic<std::size_t> seeds_taken{0};
  auto seed_taken = [&] {
    const std::size_t n = ++seeds_taken;
    if (n % 64 == 0 && seeds_total > 0)
      control.report("tracing", std::min(1.0, double(n) / double(seeds_total)));
  };
  auto trace_curvature = [&](int c) {
    const Curvature curvature = c == 0 ? Curvature::Max : Curvature::Min;
    TraceSettings ts = o.trace;
    ts.curvature = curvature;
    SegmentIndex index(max_step);
    const RidgeTracer tracer(s, ts, umbilic_set, index, control);
    const double drop_radius = 0.1 * max_step;
    std::vector<Ridge>& traced = out.ridges[c];
    // Seeds within an umbilic's snapping radius belong to the ridges traced out of it.
    auto near_umbilic = [&](Vec3 p, double radius) {
      bool near = false;
      umbilic_set.for_each_within(p, radius, [&](const Umbilic&) { near = true; });
      return near;
    };
    auto on_traced = [&](Vec3 p) { return index.distance(p, drop_radius) < drop_radius; };
    auto stands_out = [&](const RidgeJet& j) {
      if (o.skip_seeds_below <= 0 ||
          o.confidence.on_input(j.position) *
                  o.confidence.point_confidence(norm(j.grad_phi), j.separation(), j.k) >=
              o.skip_seeds_below)
        return true;
      ++skipped[c];
      return false;
    };
    auto keep = [&](Ridge&& r) {
      index.add_polyline(r.points, static_cast<int>(traced.size()));
      traced.push_back(std::move(r));
    };
    for (const UmbilicRaySeed& ray : rays) {
      seed_taken();
      if (ray.curvature != curvature) continue;
      if (on_traced(ray.jet.position)) {
        ++dropped[c];
        continue;
      }
      // Rays of an umbilic off the input are traced all the same: at a corner the fit rounded,
      // they lead onto the input (skipping them hid 0.3-0.4 % more of the fandisk's ridges).
      keep(tracer.trace(ray.jet, ray.direction, &umbilics.umbilics[ray.umbilic]));
    }
    for (const CriticalPointSeed& cp : seeds.critical_points) {
      seed_taken();
      if (cp.curvature != curvature) continue;
      ++critical[c];
      std::optional<RidgeJet> r = tracer.correct(cp.position, Vec3{1, 0, 0});
      if (!r || near_umbilic(r->position, umbilic_radius) || on_traced(r->position)) {
        ++dropped[c];
        continue;
      }
      if (stands_out(*r)) keep(tracer.trace(*r, r->t));
    }
    for (const CrossingSeed& cs : seeds.crossings) {
      if (cs.curvature != curvature) continue;
      seed_taken();
      ++crossing[c];
      control.check();
      // Cheap test first: a seed bracket already on a traced ridge.
      if (index.distance(cs.a, 0.5 * o.seed_spacing) < norm(cs.b - cs.a) &&
          on_traced(0.5 * (cs.a + cs.b))) {
        ++dropped[c];
        continue;
      }
      const Vec3 guess = refine_crossing(s, cs);
      const double bracket = norm(cs.b - cs.a);
      // A corrected point farther than the bracket from the guess is dropped, so one whose guess
      // lies well within an umbilic's radius is dropped whatever the corrector does: skip it (on
      // the CT head 250,000 of the 281,000 crossing seeds corrected were dropped as near an
      // umbilic while all its 17,932 umbilics were here, their radii covering most of the
      // skull; since the weak ones are not, ExtractionOptions::ending_umbilic_confidence).
      if (bracket < umbilic_radius &&
          near_umbilic(guess, (umbilic_radius - bracket) * (1 - 1e-9))) {
        ++dropped[c];
        continue;
      }
      std::optional<RidgeJet> r = tracer.correct(guess, cs.orient);
      if (!r || norm(r->position - guess) > bracket || near_umbilic(r->position, umbilic_radius) ||
          on_traced(r->position)) {
        ++dropped[c];
        continue;
      }
      if (stands_out(*r)) keep(tracer.trace(*r, r->t));
    }
  };
  tbb::task_group group;
  for (int c = 0; c < 2; ++c)
    if (o.curvature[c]) group.run([&, c] { trace_curvature(c); });
  group.wait();
  out.dropped = dropped[0] + dropped[1];
  out.critical_points = critical[0] + critical[1];
  out.crossings = crossing[0] + crossing[1];
  out.skipped = skipped[0] + skipped[1];
  return out;
}

}  // namespace ridges
