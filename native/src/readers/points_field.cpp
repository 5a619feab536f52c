#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetUtil.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/TopologyToLevelSet.h>

#include <algorithm>
#include <cmath>

#include "distance_smoothing.hpp"
#include "fitted_field.hpp"
#include "memory_guard.hpp"
#include "mesh_grids.hpp"
#include "ridges/error.hpp"
#include "ridges/extract/input_proximity.hpp"
#include "ridges/fit/mesh_frame.hpp"
#include "ridges/fit/point_samples.hpp"
#include "ridges/point_grid.hpp"
#include "ridges/readers/source_defaults.hpp"
#include "vdb_files.hpp"
#include "vdb_interrupter.hpp"

namespace ridges {

namespace {

constexpr double kPatchShare = 0.5;  // of the point spacing: the ring of patch samples
// A closed cloud's solid is its shell and the cavity the shell encloses: more than this many
// times the shell's own inside (3,000 points of a unit sphere: 1.43 at its first scale, where
// the spheres are 0.36 wide; of a hemisphere: exactly 1).
constexpr double kMinEnclosed = 1.02;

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

// A cloud checked once for both of its fields: every point finite, at least 4, not all at one
// place; its box and mean point spacing.
struct CheckedCloud {
  Vec3 lo, hi;
  double longest = 0, spacing = 0;
  // The area of the box's faces: an upper bound on the surface a narrow band must cover.
  double shell_area() const {
    return 2.0 * ((hi.x - lo.x) * (hi.y - lo.y) + (hi.y - lo.y) * (hi.z - lo.z) +
                  (hi.z - lo.z) * (hi.x - lo.x));
  }
};

CheckedCloud check_cloud(const std::vector<Vec3>& pts) {
  if (pts.size() < 4) throw Error("the point cloud has fewer than 4 points");
  CheckedCloud c;
  c.lo = {INFINITY, INFINITY, INFINITY};
  c.hi = {-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!is_finite(pts[i])) throw Error("point " + std::to_string(i) + " is not finite");
    for (int a = 0; a < 3; ++a) {
      c.lo[a] = std::min(c.lo[a], pts[i][a]);
      c.hi[a] = std::max(c.hi[a], pts[i][a]);
    }
  }
  c.longest = std::max({c.hi.x - c.lo.x, c.hi.y - c.lo.y, c.hi.z - c.lo.z});
  if (!(c.longest > 0)) throw Error("all points coincide");
  c.spacing = mean_spacing(pts, c.longest / std::cbrt(static_cast<double>(pts.size())));
  return c;
}

// The level set of the union of spheres of `radius` around the points (radius at least 1.5
// voxels, or OpenVDB skips the particle).
openvdb::FloatGrid::Ptr sphere_union(const std::vector<Vec3>& pts, double voxel, double radius,
                                     float half_width, const RunControl& control) {
  ParticleList list;
  list.radius = radius;
  for (const Vec3& p : pts) list.p.emplace_back(p.x, p.y, p.z);
  openvdb::FloatGrid::Ptr grid = openvdb::createLevelSet<openvdb::FloatGrid>(voxel, half_width);
  {
    VdbInterrupter stop(control, "points to distance field");
    openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*grid, &stop);
    raster.rasterizeSpheres(list);
    raster.finalize(true);
  }
  control.check();  // the rasterizer returns early when interrupted
  if (grid->activeVoxelCount() == 0)
    throw Error("the point cloud gave no surface (" + std::to_string(pts.size()) +
                " points): too few or too sparse");
  return grid;
}

}  // namespace

MeshGrid points_level_set(const std::vector<Vec3>& pts, const SourceSpec& spec,
                          const RunControl& control) {
  initialize_openvdb();
  const CheckedCloud cloud = check_cloud(pts);
  // Spheres of twice the point spacing close the gaps between samples.
  const double radius = 2.0 * cloud.spacing;
  const double voxel =
      std::min(cloud.longest / (spec.resolution > 0 ? spec.resolution : kDistanceFieldResolution),
               radius / 1.6);
  const float half_width = static_cast<float>(spec.degree + 3);
  check_memory(narrow_band_bytes(cloud.shell_area(), voxel, 2 * half_width),
               "point cloud: at this resolution the distance field", "lower --resolution");
  openvdb::FloatGrid::Ptr grid = sphere_union(pts, voxel, radius, half_width, control);
  smooth_distance(*grid, smoothing_passes(spec, SourceKind::Points), 1, control);
  MeshGrid out;
  out.grid = grid;
  out.iso = 0.0;
  out.notices.push_back("point cloud: union of spheres of radius " + std::to_string(radius) +
                        " (twice the mean point spacing)");
  return out;
}

namespace {

// A closed cloud as a solid (interior below 0): the union of spheres around its points is a
// shell, and its enclosed cavity the inside; topologyToLevelSet turns shell and cavity into one
// blocky distance, the fit's start and band. Its zero set lies about a sphere radius outside
// the points; the band reaches past them. With `check_open`, null when the shell encloses
// (almost) nothing: an open cloud (a scan of one side), whose "solid" would be the shell itself,
// a slab with the points in its middle.
openvdb::FloatGrid::Ptr solid_level_set(const std::vector<Vec3>& pts, double voxel, double radius,
                                        int half_width, bool check_open,
                                        const RunControl& control) {
  const openvdb::FloatGrid::Ptr shell =
      sphere_union(pts, voxel, radius, static_cast<float>(half_width), control);
  const openvdb::BoolGrid::Ptr solid = openvdb::tools::extractEnclosedRegion(*shell);
  control.check();
  if (check_open) {
    openvdb::Index64 inside_shell = 0;
    for (auto v = shell->cbeginValueOn(); v; ++v)
      if (*v < 0) ++inside_shell;
    if (static_cast<double>(solid->activeVoxelCount()) <
        kMinEnclosed * static_cast<double>(inside_shell))
      return nullptr;
  }
  openvdb::FloatGrid::Ptr out = openvdb::tools::topologyToLevelSet(*solid, half_width, 0);
  out->setTransform(shell->transform().copy());
  control.check();
  return out;
}

}  // namespace

LoadedSource points_to_surface(const std::vector<Vec3>& pts, const SourceSpec& spec,
                               const RunControl& control) {
  const MemoryBudget budget(spec.max_memory);  // as mesh_to_surface: callers may not set it
  // The fitted field, at the scale the cloud's spacing and noise give as for a mesh, halved
  // while the fit loses parts (the kitten's ears) or detail. A resolution or smoothing asks for
  // the distance field of spheres (as it did by default before session 11).
  if (spec.resolution > 0 || spec.smoothing >= 0)
    return level_set_source(points_level_set(pts, spec, control), spec, SourceKind::Points);
  initialize_openvdb();
  const CheckedCloud cloud = check_cloud(pts);
  const double spacing = cloud.spacing;
  const double size = model_size(pts);

  // With samples of each point's quadric half a spacing around it: between the points the fit
  // had none, and its penalty acts only at samples (the kitten at --scale 0.05: 1,121 ridges
  // without them, 174 with).
  PointSamples samples =
      sample_points(pts, 2.5 * spacing, control.part(0, 0.1), kPatchShare * spacing);
  if (samples.samples.size() < 4)
    throw Error("the point cloud is too sparse: fewer than 4 points have 10 neighbours within " +
                std::to_string(2.5 * spacing));
  // The fit happens in the cloud's own frame (fit/mesh_frame.hpp), so it turns with the cloud.
  const RigidMotion frame = surface_frame(samples.samples).world_from_frame;
  std::vector<Vec3> local(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) local[i] = frame.apply_inverse(pts[i]);
  for (FitSample& s : samples.samples) {
    s.position = frame.apply_inverse(s.position);
    s.normal = frame.rotate_inverse(s.normal);
  }
  // Points say nothing of the surface between them: it is known to about the sag of a
  // quadric over a spacing, e^2 kappa / 32, as a mesh's Phong triangles are (mesh_measures.cpp).
  // Without this floor exactly placed points (a sphere's) have no noise, and every wiggle the
  // knot grid leaves stands out (3,000 points of a sphere: 16,373 ridges).
  const double sag = spacing * spacing * samples.typical_curvature / 32;
  const double measured = std::hypot(samples.noise, sag);
  const double noise = std::min(measured, kMaxNoise * size);  // the scale's (mesh_noise)
  MeshScales scales =
      sampled_scales(spec, size, cloud.longest, spacing, noise, samples.typical_curvature);
  bool open = false, first = true;
  const FittedField fit = fit_halving(
      scales, finest_scales(size, spacing), spec, size, noise, control.part(0.1, 1),
      [&](const MeshScales& s, const RunControl& part,
          std::function<bool(const SplineFitReport&)> give_up) {
        // Spheres close the gaps between points; OpenVDB skips spheres under 1.5 voxels.
        const double radius = std::max(2.0 * spacing, 1.6 * s.voxel);
        const int half_width = spec.degree + 3 + static_cast<int>(std::ceil(radius / s.voxel));
        check_memory(narrow_band_bytes(cloud.shell_area(), s.voxel, 2.0 * half_width),
                     "point cloud: at this feature scale the distance field",
                     "use a larger --scale");
        // Open or closed is decided once, at the first (coarsest) scale: the finer scales' smaller
        // spheres may open gaps of a closed cloud, and throwing its coarser fit away for the
        // distance field of spheres then would be wrong.
        const openvdb::FloatGrid::Ptr solid = solid_level_set(
            local, s.voxel, radius, half_width, /*check_open=*/first, part.part(0, 0.3));
        first = false;
        if (!solid) {  // an empty fit ends the halving (it does not stray); the caller sees `open`
          open = true;
          return FittedField{};
        }
        return fit_level_set(*solid, samples.samples, s.feature, spec.degree, part.part(0.3, 1), {},
                             std::move(give_up));
      });

  if (open) {
    MeshGrid g = points_level_set(pts, spec, control);
    g.notices.push_back(
        "the point cloud encloses nothing (open, a scan of one side, or thinner than twice the "
        "spacing of its points?): its field is the distance of spheres around the points, a "
        "shell whose ridges lie on both sides");
    return level_set_source(std::move(g), spec, SourceKind::Points);
  }
  LoadedSource out =
      fitted_source(fit, spec, SourceKind::Points, scales.feature, measured, "the points lie",
                    "or the cloud is open: --smoothing 2 gives the distance field of spheres");
  out.world_from_field = frame;
  out.sample_spacing = spacing;
  // As for meshes (mesh_field.cpp), and a spacing more: between points the surface is not known.
  out.input =
      std::make_shared<InputProximity>(std::move(local), std::vector<std::array<std::int32_t, 3>>{},
                                       SplineFitOptions{}.lost_fraction * scales.feature + spacing);
  return out;
}

}  // namespace ridges
