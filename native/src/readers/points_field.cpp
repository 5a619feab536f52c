#include <openvdb/openvdb.h>
#include <openvdb/tools/ParticlesToLevelSet.h>

#include <algorithm>
#include <cmath>

#include "distance_smoothing.hpp"
#include "memory_guard.hpp"
#include "mesh_grids.hpp"
#include "ridges/error.hpp"
#include "ridges/point_grid.hpp"
#include "ridges/readers/source_defaults.hpp"
#include "vdb_files.hpp"
#include "vdb_interrupter.hpp"

namespace ridges {

namespace {

struct ParticleList {
  using PosType = openvdb::Vec3R;
  std::vector<openvdb::Vec3R> p;
  double radius = 1;
  std::size_t size() const { return p.size(); }
  void getPos(std::size_t n, openvdb::Vec3R& xyz) const { xyz = p[n]; }
  void getPosRad(std::size_t n, openvdb::Vec3R& xyz, openvdb::Real& r) const {
    xyz = p[n];
    r = radius;
  }
};

// Mean distance to the nearest other point, over a sample of at most 2000 points.
double mean_spacing(const std::vector<Vec3>& pts, double cell) {
  PointGrid grid(cell);
  for (std::size_t i = 0; i < pts.size(); ++i) grid.add(pts[i], static_cast<int>(i));
  const std::size_t stride = std::max<std::size_t>(1, pts.size() / 2000);
  double sum = 0;
  int count = 0;
  for (std::size_t i = 0; i < pts.size(); i += stride) {
    double best = INFINITY;
    grid.for_each_near(pts[i], [&](int id, Vec3 q) {
      // Duplicates do not count: the nearest other point is the nearest distinct one.
      const double d = norm(q - pts[i]);
      if (static_cast<std::size_t>(id) != i && d > 0) best = std::min(best, d);
    });
    if (std::isfinite(best)) {
      sum += best;
      ++count;
    }
  }
  return count ? sum / count : cell;
}

}  // namespace

MeshGrid points_level_set(const std::vector<Vec3>& pts, const SourceSpec& spec,
                          const RunControl& control) {
  initialize_openvdb();
  if (pts.size() < 4) throw Error("the point cloud has fewer than 4 points");
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!is_finite(pts[i])) throw Error("point " + std::to_string(i) + " is not finite");
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], pts[i][a]);
      hi[a] = std::max(hi[a], pts[i][a]);
    }
  }
  const double longest = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  if (!(longest > 0)) throw Error("all points coincide");
  const double spacing = mean_spacing(pts, longest / std::cbrt(static_cast<double>(pts.size())));
  // Spheres of twice the point spacing close the gaps between samples; the voxel must be at
  // most radius / 1.5 or OpenVDB skips the particle.
  ParticleList list;
  list.radius = 2.0 * spacing;
  const double voxel =
      std::min(longest / (spec.resolution > 0 ? spec.resolution : kDistanceFieldResolution),
               list.radius / 1.6);
  const float half_width = static_cast<float>(spec.degree + 3);
  const double shell_area = 2.0 * ((hi.x - lo.x) * (hi.y - lo.y) + (hi.y - lo.y) * (hi.z - lo.z) +
                                   (hi.z - lo.z) * (hi.x - lo.x));
  check_memory(narrow_band_bytes(shell_area, voxel, 2 * half_width),
               "point cloud: at this resolution the distance field", "lower --resolution");
  for (const Vec3& p : pts) list.p.emplace_back(p.x, p.y, p.z);
  openvdb::FloatGrid::Ptr grid = openvdb::createLevelSet<openvdb::FloatGrid>(voxel, half_width);
  VdbInterrupter stop(control, "points to distance field");
  openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*grid, &stop);
  raster.rasterizeSpheres(list);
  raster.finalize(true);
  control.check();  // the rasterizer returns early when interrupted
  if (grid->activeVoxelCount() == 0)
    throw Error("the point cloud gave no surface (" + std::to_string(pts.size()) +
                " points): too few or too sparse");
  smooth_distance(*grid, smoothing_passes(spec, SourceKind::Points), 1, control);
  MeshGrid out;
  out.grid = grid;
  out.iso = 0.0;
  out.notices.push_back("point cloud: union of spheres of radius " + std::to_string(list.radius) +
                        " (twice the mean point spacing)");
  return out;
}

LoadedSource points_to_surface(const std::vector<Vec3>& pts, const SourceSpec& spec,
                               const RunControl& control) {
  return level_set_source(points_level_set(pts, spec, control), spec, SourceKind::Points);
}

}  // namespace ridges
