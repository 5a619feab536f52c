#include "ridges/extract/umbilics.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdint>
#include <optional>

#include "ridges/extract/umbilic_geometry.hpp"
#include "ridges/point_grid.hpp"

namespace ridges {

namespace {

// Umbilics found from several loops are the same point: merge those closer than `radius`.
std::vector<Vec3> merge_points(const std::vector<Vec3>& points, double radius) {
  std::vector<Vec3> out;
  PointGrid kept(radius);
  for (const Vec3& p : points) {
    bool seen = false;
    kept.for_each_within(p, radius, [&](int, Vec3) { seen = true; });
    if (seen) continue;
    kept.add(p, static_cast<int>(out.size()));
    out.push_back(p);
  }
  return out;
}

}  // namespace

UmbilicStageResult find_umbilics(const Surface& s, const std::vector<Vec3>& candidates,
                                 const UmbilicOptions& o, const RunControl& control) {
  UmbilicStageResult out;
  const std::vector<Vec3> found = merge_points(candidates, o.merge_radius);
  out.umbilics.resize(found.size());
  tbb::parallel_for(std::size_t{0}, found.size(), [&](std::size_t i) {
    control.check();
    out.umbilics[i] = classify_umbilic(s, found[i], 0.5 * o.radius);
  });
  std::erase_if(out.umbilics, [&](const Umbilic& u) { return std::abs(u.k) < o.flat_curvature; });
  control.report("umbilics", 0.5);

  // Where the ridges leave each umbilic (in parallel; kept in umbilic order). A ray's point is
  // corrected onto its ridge; one that slides away belongs to no ridge of this umbilic.
  const std::vector<Umbilic> none;
  const UmbilicSet no_umbilics(none, o.radius);
  SegmentIndex nothing_traced(o.radius);
  std::vector<std::vector<UmbilicRaySeed>> rays_of(out.umbilics.size());
  tbb::parallel_for(std::size_t{0}, out.umbilics.size(), [&](std::size_t ui) {
    control.check();
    const Umbilic& u = out.umbilics[ui];
    for (const UmbilicRay& ray : umbilic_rays(s, u.position, o.radius)) {
      if (!o.curvature[ray.curvature == Curvature::Max ? 0 : 1]) continue;
      TraceSettings settings = o.trace;
      settings.curvature = ray.curvature;
      const RidgeTracer probe(s, settings, no_umbilics, nothing_traced);
      std::optional<RidgeJet> r = probe.correct(ray.point, ray.orient);
      if (r && norm(r->position - ray.point) < 0.3 * o.radius)
        rays_of[ui].push_back({ray.curvature, *r, normalized(r->position - u.position), ui});
    }
  });
  for (const auto& list : rays_of) out.rays.insert(out.rays.end(), list.begin(), list.end());
  return out;
}

UmbilicStageResult umbilics_where(const UmbilicStageResult& all,
                                  const std::function<bool(const Umbilic&)>& keep) {
  UmbilicStageResult out;
  std::vector<std::size_t> index(all.umbilics.size(), SIZE_MAX);
  for (std::size_t i = 0; i < all.umbilics.size(); ++i)
    if (keep(all.umbilics[i])) {
      index[i] = out.umbilics.size();
      out.umbilics.push_back(all.umbilics[i]);
    }
  for (const UmbilicRaySeed& ray : all.rays)
    if (index[ray.umbilic] != SIZE_MAX) {
      out.rays.push_back(ray);
      out.rays.back().umbilic = index[ray.umbilic];
    }
  return out;
}

}  // namespace ridges
