#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <string>

#include "distance_smoothing.hpp"
#include "fitted_field.hpp"
#include "memory_guard.hpp"
#include "mesh_grids.hpp"
#include "ridges/error.hpp"
#include "ridges/extract/input_proximity.hpp"
#include "ridges/fit/mesh_frame.hpp"
#include "ridges/fit/mesh_measures.hpp"
#include "ridges/fit/surface_samples.hpp"
#include "ridges/fit/winding_number.hpp"
#include "ridges/readers/source_defaults.hpp"
#include "vdb_field.hpp"
#include "vdb_files.hpp"
#include "vdb_interrupter.hpp"

namespace ridges {

namespace {

// A mesh checked and measured once, for both of its fields.
struct CheckedMesh {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;  // degenerate and repeated ones dropped
  double area = 0, longest = 0, median_edge = 0;
  bool closed_manifold = true;
  std::size_t boundary_edges = 0;  // in one triangle only
  std::size_t degenerate = 0, duplicates = 0, unused = 0;
};

template <typename Notices>
void add_repair_notices(const CheckedMesh& m, Notices& out) {
  if (m.degenerate)
    out.notices.push_back(std::to_string(m.degenerate) + " degenerate triangles were ignored");
  if (m.duplicates)
    out.notices.push_back(std::to_string(m.duplicates) + " repeated triangles were ignored");
  if (m.unused)
    out.notices.push_back(std::to_string(m.unused) +
                          " vertices that no triangle uses (loose ones) were ignored");
}

CheckedMesh check_mesh(const TriangleMesh& mesh, const RunControl& control) {
  const std::size_t nv = mesh.xyz.size() / 3, nf = mesh.faces.size() / 3;
  if (mesh.xyz.size() % 3 || mesh.faces.size() % 3)
    throw Error("mesh arrays must hold 3 numbers per vertex and 3 indices per triangle");
  if (nv == 0 || nf == 0) throw Error("the mesh is empty (no vertices or no triangles)");
  CheckedMesh out;
  out.points.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const Vec3 p{mesh.xyz[3 * v], mesh.xyz[3 * v + 1], mesh.xyz[3 * v + 2]};
    if (!is_finite(p)) throw Error("mesh vertex " + std::to_string(v) + " is not finite");
    out.points[v] = openvdb::Vec3s(mesh.xyz[3 * v], mesh.xyz[3 * v + 1], mesh.xyz[3 * v + 2]);
  }
  // Vertices at one position are one (the files' readers weld them; meshes through the C ABI
  // come as the program had them, split at its seams and hard edges: a closed surface would read
  // as open, and its seams as boundaries).
  std::vector<std::int32_t> same(nv);
  std::size_t welded = 0;
  {
    std::map<std::array<float, 3>, std::int32_t> first;
    for (std::size_t v = 0; v < nv; ++v) {
      const auto [it, added] = first.emplace(
          std::array<float, 3>{mesh.xyz[3 * v], mesh.xyz[3 * v + 1], mesh.xyz[3 * v + 2]},
          static_cast<std::int32_t>(v));
      same[v] = it->second;
      welded += !added;
    }
  }
  // Triangles: indices checked; degenerate ones (repeated vertex or zero area) dropped.
  out.triangles.reserve(nf);
  std::set<std::array<std::int32_t, 3>> seen;
  for (std::size_t f = 0; f < nf; ++f) {
    if (f % 65536 == 0) control.check();
    const std::int32_t* given = &mesh.faces[3 * f];
    for (int k = 0; k < 3; ++k)
      if (given[k] < 0 || static_cast<std::size_t>(given[k]) >= nv)
        throw Error("triangle " + std::to_string(f) + " refers to vertex " +
                    std::to_string(given[k]) + ", but the mesh has " + std::to_string(nv));
    const std::int32_t t[3] = {same[given[0]], same[given[1]], same[given[2]]};
    const openvdb::Vec3s e1 = out.points[t[1]] - out.points[t[0]],
                         e2 = out.points[t[2]] - out.points[t[0]];
    const double a = 0.5 * e1.cross(e2).length();
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || !(a > 0)) {
      ++out.degenerate;
      continue;
    }
    // A triangle repeated (in any order or winding) counts once: repeats would add to the area
    // the memory estimate reads, and make a closed surface look non-manifold.
    std::array<std::int32_t, 3> key{t[0], t[1], t[2]};
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second) {
      ++out.duplicates;
      continue;
    }
    out.area += a;
    out.triangles.emplace_back(t[0], t[1], t[2]);
  }
  if (out.triangles.empty()) throw Error("the mesh has only degenerate triangles");
  // Loose vertices would count in the model's size, frame and bounds: they are dropped.
  std::vector<std::int32_t> index(nv, -1);
  for (const openvdb::Vec3I& t : out.triangles)
    for (int k = 0; k < 3; ++k) index[t[k]] = 0;
  std::vector<openvdb::Vec3s> used;
  for (std::size_t v = 0; v < nv; ++v)
    if (index[v] == 0) {
      index[v] = static_cast<std::int32_t>(used.size());
      used.push_back(out.points[v]);
    }
  if (used.size() < nv) {
    out.unused = nv - used.size() - welded;
    out.points = std::move(used);
    for (openvdb::Vec3I& t : out.triangles)
      t = openvdb::Vec3I(index[t[0]], index[t[1]], index[t[2]]);
  }
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (const openvdb::Vec3s& p : out.points)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], double(p[a]));
      hi[a] = std::max(hi[a], double(p[a]));
    }
  std::map<std::pair<std::int32_t, std::int32_t>, int> edges;
  for (const openvdb::Vec3I& t : out.triangles)
    for (int k = 0; k < 3; ++k) {
      std::int32_t a0 = static_cast<std::int32_t>(t[k]),
                   b0 = static_cast<std::int32_t>(t[(k + 1) % 3]);
      if (a0 > b0) std::swap(a0, b0);
      ++edges[{a0, b0}];
    }
  for (const auto& [e, count] : edges) {
    out.closed_manifold &= count == 2;
    out.boundary_edges += count == 1;
  }
  out.longest = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  if (!(out.longest > 0)) throw Error("the mesh is flat in every direction");
  std::vector<double> lengths;
  lengths.reserve(edges.size());
  for (const auto& [e, count] : edges)
    lengths.push_back((out.points[e.first] - out.points[e.second]).length());
  std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  out.median_edge = lengths[lengths.size() / 2];
  return out;
}

}  // namespace

double model_size(const std::vector<Vec3>& points) {
  Vec3 centroid{0, 0, 0};
  for (const Vec3& p : points) centroid = centroid + p;
  centroid = (1.0 / static_cast<double>(points.size())) * centroid;
  double size = 0;
  for (const Vec3& p : points) size = std::max(size, 2 * norm(p - centroid));
  return size;
}

double mesh_noise(const MeshMeasures& m, double size) {
  // A polyhedron of a few faces (a cube) has corners, not noise: its scale must not grow with
  // them (the confidence takes the measured noise, mesh_to_surface).
  return std::min(m.noise, kMaxNoise * size);
}

namespace {

// At least 1/400 and at most 1/4 of the model (a cube of 12 triangles still has features
// smaller than itself).
double clamped_feature(double feature, double size) {
  return std::clamp(feature, size / 400, size / 4);
}

}  // namespace

double knot_spacing(double feature, double size, double spacing) {
  // Three knots per feature (finer ones cost time and make the fit converge slowly, coarser
  // ones cannot follow what the penalty leaves), five where that keeps them 3 spacings apart
  // (mesh_grids.hpp), within the resolutions a mesh needs.
  const double per_feature = spacing > 0 && feature >= kFineKnotSpacings * spacing ? 5 : 3;
  return std::clamp(feature / per_feature, size / 320, size / 16);
}

double noise_feature_scale(double noise, double kappa) {
  if (!(kappa > 0 && noise > 0)) return 0;
  return 2 * std::numbers::pi * std::cbrt(0.5 * noise / (kNoiseShare * kappa * kappa));
}

namespace {

// The smallest feature that stands out of the noise: where noise of the measured amplitude,
// smoothed at L, puts less than kNoiseShare of a typical third derivative (curvature^2) into
// phi (the confidence model of confidence.hpp, inverted), at most kMaxEdgesPerFeature spacings.
double noise_scale(double noise, double kappa, double spacing) {
  return std::min(noise_feature_scale(noise, kappa), kMaxEdgesPerFeature * spacing);
}

}  // namespace

MeshScales sampled_scales(const SourceSpec& spec, double size, double longest, double spacing,
                          double noise, double kappa) {
  MeshScales s;
  // Clean samplings get a few spacings (clamped_feature bounds it).
  s.feature =
      spec.scale > 0
          ? spec.scale
          : clamped_feature(
                std::max(kEdgesPerFeature * spacing, noise_scale(noise, kappa, spacing)), size);
  // --resolution counts voxels along the longest side, as for every grid the tool makes.
  s.voxel = spec.resolution > 0 ? longest / spec.resolution : knot_spacing(s.feature, size);
  return s;
}

MeshScales mesh_scales(const SourceSpec& spec, double size, double longest, const MeshMeasures& m) {
  const double noise = mesh_noise(m, size), kappa = m.typical_curvature();
  MeshScales s = sampled_scales(spec, size, longest, m.median_edge, noise, kappa);
  // Meshes only: the noise's scale where the clamp cut it (MeshScales::wider), unless the noise
  // is the kMaxNoise cap (no measure). A cloud's, widened, was a little closer to the closed form
  // at 2.5 times the time (the 50-sample ellipsoid's cloud at 1.99 instead of 1.50: min ridges
  // 83 % on instead of 79 %, 4.2-4.9 s instead of 1.6-2.2: two whole fits, each with its own
  // level set of spheres).
  const double wanted = noise_scale(noise, kappa, m.median_edge);
  if (spec.scale <= 0 && spec.resolution <= 0 && noise < kMaxNoise * size && wanted > s.feature)
    s.wider = std::min(wanted, kWidestFeature * size);
  // Meshes only: five knots per feature for the accepted fit where the edges allow
  // (knot_spacing, fit_halving). A cloud's fit there was worse (the 50-sample ellipsoid's
  // cloud: its max ridges 0.87 on the closed form instead of 0.99; 14 ridges instead of 9 at
  // --scale 1.5).
  s.spacing = m.median_edge;
  return s;
}

MeshScales finest_scales(double size, double spacing) {
  MeshScales s;
  s.feature = clamped_feature(kEdgesPerFeature * spacing, size);
  s.voxel = knot_spacing(s.feature, size);
  return s;
}

namespace {

// The triangles wound so that the enclosed volume is positive (a mesh wound inward, or an open
// one mostly so, would otherwise have winding number -1 inside).
std::vector<std::array<std::int32_t, 3>> outward(
    const std::vector<Vec3>& v, std::vector<std::array<std::int32_t, 3>> triangles) {
  double volume = 0;
  for (const auto& t : triangles) volume += dot(v[t[0]], cross(v[t[1]], v[t[2]]));
  if (volume < 0)
    for (auto& t : triangles) std::swap(t[1], t[2]);
  return triangles;
}

// True when no edge is run the same way by two triangles: no neighbours are wound against each
// other. (A sheet that encloses nothing, a plane, is wound consistently and still has no side
// near winding number 0 or 1: misoriented_share cannot tell the two apart.) Not a share: a mesh
// half of whose triangles are flipped disagrees only along the seam.
bool wound_consistently(const std::vector<std::array<std::int32_t, 3>>& triangles) {
  std::set<std::pair<std::int32_t, std::int32_t>> directed;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k)
      if (!directed.insert({t[k], t[(k + 1) % 3]}).second) return false;
  return true;
}

// Both sides of a sample of the triangles (about 4096 of them estimate a share to about 1 %):
// the winding number a step off each centroid along its normal, and the triangle's area.
struct SidedSamples {
  std::vector<double> area, front, back;
};
SidedSamples sided_samples(const WindingNumber& w, const std::vector<Vec3>& v,
                           const std::vector<std::array<std::int32_t, 3>>& triangles, double step,
                           const RunControl& control) {
  const std::size_t stride = std::max<std::size_t>(1, triangles.size() / 4096);
  const std::size_t count = (triangles.size() + stride - 1) / stride;
  SidedSamples out{std::vector<double>(count), std::vector<double>(count),
                   std::vector<double>(count)};
  tbb::parallel_for(std::size_t(0), count, [&](std::size_t i) {
    if (i % 1024 == 0) control.check();
    const auto& t = triangles[i * stride];
    const Vec3 n = cross(v[t[1]] - v[t[0]], v[t[2]] - v[t[0]]);
    out.area[i] = 0.5 * norm(n);
    const Vec3 c = (1.0 / 3) * (v[t[0]] + v[t[1]] + v[t[2]]);
    const Vec3 off = (step / std::max(norm(n), 1e-300)) * n;
    out.front[i] = w.at(c + off);
    out.back[i] = w.at(c - off);
  });
  return out;
}

// A consistently wound mesh has winding number level - 1/2 and level + 1/2 on either side of
// every triangle, level 1/2 for a closed mesh (0 and 1; other values only near its holes);
// where neighbours disagree, parts cancel and values in between appear. The share of the area
// with a side farther than 1/4 from both.
inline constexpr double kMaxMisoriented = 0.1;
inline constexpr double kSheetStep = 0.01;  // median edges
double misoriented_share(const SidedSamples& s, double level) {
  const auto off = [level](double x) {
    return std::min(std::abs(x - (level - 0.5)), std::abs(x - (level + 0.5))) > 0.25;
  };
  double total = 0, wrong = 0;
  for (std::size_t i = 0; i < s.area.size(); ++i) {
    total += s.area[i];
    wrong += off(s.front[i]) || off(s.back[i]) ? s.area[i] : 0.0;
  }
  return total > 0 ? wrong / total : 0.0;
}

// A sheet (a plane, a terrain, a scan of one side) encloses nothing: its winding number is
// w - 1/2 and w + 1/2 on its two sides, with w from -1/2 to 1/2 along it (0 on a plane). The
// area-weighted median of w: the level that tells its sides apart where one level can.
double sheet_level(const SidedSamples& s) {
  std::vector<std::pair<double, double>> mid(s.area.size());
  double total = 0;
  for (std::size_t i = 0; i < mid.size(); ++i) {
    mid[i] = {0.5 * (s.front[i] + s.back[i]), s.area[i]};
    total += s.area[i];
  }
  std::sort(mid.begin(), mid.end());
  double below = 0;
  for (const auto& [w, area] : mid)
    if ((below += area) >= 0.5 * total) return w;
  return 0.5;
}

FittedField fit_mesh(const CheckedMesh& m, const std::vector<Vec3>& vertices,
                     const std::vector<std::array<std::int32_t, 3>>& triangles,
                     const MeshScales& scales, const SourceSpec& spec, const RunControl& control,
                     WindingSign winding, std::function<bool(const SplineFitReport&)> give_up) {
  const float half_width = static_cast<float>(spec.degree + 3);
  check_memory(narrow_band_bytes(m.area, scales.voxel, 2 * half_width),
               "mesh: at this feature scale the distance field", "use a larger --scale");
  openvdb::FloatGrid::Ptr level_set;
  {
    const RunControl part = control.part(0, 0.3);  // the interrupter keeps a reference
    VdbInterrupter stop(part, "mesh to distance field");
    const openvdb::math::Transform::Ptr xform =
        openvdb::math::Transform::createLinearTransform(scales.voxel);
    // Open meshes: the unsigned distance, signed by the winding number in fit_level_set.
    level_set = winding.number ? openvdb::tools::meshToUnsignedDistanceField<openvdb::FloatGrid>(
                                     stop, *xform, m.points, m.triangles,
                                     std::vector<openvdb::Vec4I>(), half_width)
                               : openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(
                                     stop, *xform, m.points, m.triangles, half_width);
  }
  control.check();
  MeshSamplingOptions sampling;
  // Samples one knot apart: the penalty acts only where there are samples (two knots apart
  // gave the camel 2.4x the ridges).
  sampling.spacing = scales.voxel;
  return fit_level_set(*level_set, sample_mesh(vertices, triangles, sampling), scales.feature,
                       spec.degree, control.part(0.3, 1), winding, std::move(give_up));
}

}  // namespace

namespace {

// The distance field alone (open meshes, `convert`), of a checked mesh.
MeshGrid level_set_of(const CheckedMesh& m, const SourceSpec& spec, const RunControl& control) {
  const double voxel =
      m.longest / (spec.resolution > 0 ? spec.resolution : kDistanceFieldResolution);
  // Facets much larger than a voxel are geometry to the distance field: their creases would come
  // out as a grid of ridges. The smoothing then spans half the median edge (up to 4 voxels),
  // and the narrow band widens so the filter never reaches its edge.
  const int width = std::clamp(static_cast<int>(std::lround(0.5 * m.median_edge / voxel)), 1, 4);
  const float half_width = static_cast<float>(spec.degree + 3 + 4 * (width - 1));
  check_memory(narrow_band_bytes(m.area, voxel, 2 * half_width),
               "mesh: at this resolution the distance field", "lower --resolution");

  MeshGrid out;
  VdbInterrupter stop(control, "mesh to distance field");
  const openvdb::math::Transform::Ptr xform =
      openvdb::math::Transform::createLinearTransform(voxel);
  if (m.closed_manifold) {
    out.grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(stop, *xform, m.points,
                                                                  m.triangles, half_width);
    out.iso = 0.0;
    const int passes = smoothing_passes(spec, SourceKind::Mesh);
    smooth_distance(*out.grid, passes, width, control);
    if (passes > 0 && width > 1)
      out.notices.push_back("the mesh's edges (median " + std::to_string(m.median_edge) +
                            ") are longer than a voxel (" + std::to_string(voxel) +
                            "): smoothed over " + std::to_string(width) + " voxels");
  } else {
    out.grid = openvdb::tools::meshToUnsignedDistanceField<openvdb::FloatGrid>(
        stop, *xform, m.points, m.triangles, std::vector<openvdb::Vec4I>(), 2 * half_width);
    // Smoothing raises the field's minimum along the mesh; the isovalue keeps clear of it.
    const int passes = smoothing_passes(spec, SourceKind::Mesh);
    smooth_distance(*out.grid, passes, 1, control);
    out.iso = voxel * (1 + passes);
    out.notices.push_back(
        "the mesh is open or not manifold: using the unsigned distance, isovalue " +
        std::to_string(out.iso) + ": ridges lie on a thin shell around it");
  }
  add_repair_notices(m, out);
  return out;
}

}  // namespace

MeshGrid mesh_level_set(const TriangleMesh& mesh, const SourceSpec& spec,
                        const RunControl& control) {
  initialize_openvdb();
  return level_set_of(check_mesh(mesh, control), spec, control);
}

LoadedSource level_set_source(MeshGrid&& g, const SourceSpec& spec, SourceKind kind) {
  LoadedSource out = vdb_grid_source<openvdb::FloatGrid>(g.grid, spec.degree);
  out.surface.iso = spec.iso.value_or(g.iso);
  out.surface.interior = spec.interior.value_or(source_defaults(kind).interior);
  out.kind = kind == SourceKind::Mesh ? "mesh" : "points";
  out.flat_curvature = source_defaults(kind).flat_curvature;
  out.notices = std::move(g.notices);
  return out;
}

LoadedSource mesh_to_surface(const TriangleMesh& mesh, const SourceSpec& spec,
                             const RunControl& control) {
  initialize_openvdb();
  const MemoryBudget budget(spec.max_memory);
  CheckedMesh m = check_mesh(mesh, control);

  std::vector<Vec3> vertices(m.points.size());
  for (std::size_t v = 0; v < vertices.size(); ++v)
    vertices[v] = {m.points[v].x(), m.points[v].y(), m.points[v].z()};
  std::vector<std::array<std::int32_t, 3>> triangles(m.triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) triangles[f][k] = static_cast<std::int32_t>(m.triangles[f][k]);
  // Everything below happens in the mesh's own frame (fit/mesh_frame.hpp), so that the field
  // turns and moves with the mesh; results go back to the world through world_from_field.
  const RigidMotion frame = mesh_frame(vertices, triangles).world_from_frame;
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    vertices[v] = frame.apply_inverse(vertices[v]);
    m.points[v] =
        openvdb::Vec3s(static_cast<float>(vertices[v].x), static_cast<float>(vertices[v].y),
                       static_cast<float>(vertices[v].z));
  }

  // Open or non-manifold meshes get their inside from the generalised winding number: above 1/2
  // where it closes holes, above a sheet's own level where the mesh encloses nothing. Only one
  // whose triangles disagree about which side is out falls back to a shell around it.
  std::optional<WindingNumber> winding;
  WindingSign inside;
  std::string open_notice;
  bool sheet_path = false;
  if (!m.closed_manifold) {
    const std::vector<std::array<std::int32_t, 3>> as_wound = triangles;
    triangles = outward(vertices, std::move(triangles));  // inside: winding number +1, not -1
    winding.emplace(vertices, triangles);
    inside.number = &*winding;
    const double mixed = misoriented_share(
        sided_samples(*winding, vertices, triangles, 0.25 * m.median_edge, control), 0.5);
    const bool consistent = wound_consistently(triangles);
    double sheet = 0.5, sheet_mixed = 1;
    if (mixed > kMaxMisoriented && consistent) {
      // Just off the triangles: a step of a quarter edge off a plane of two triangles already
      // sees a winding number 0.2 short of 1/2.
      const SidedSamples sides =
          sided_samples(*winding, vertices, triangles, kSheetStep * m.median_edge, control);
      sheet = sheet_level(sides);
      sheet_mixed = misoriented_share(sides, sheet);
    }
    if (mixed <= kMaxMisoriented) {
      open_notice = "the mesh is open (" + std::to_string(m.boundary_edges) +
                    " boundary edges) or not manifold: its holes are closed where its winding "
                    "number is 1/2; ridges near them follow those caps";
    } else if (sheet_mixed <= kMaxMisoriented) {
      // A sheet's volume about the origin means nothing: its outside is where its triangles'
      // normals point, as the file has them (a scan of a bowl's inside is concave). Turning
      // them back negates the winding number, and with it the level.
      if (as_wound != triangles) {
        triangles = as_wound;
        winding.emplace(vertices, triangles);
        sheet = -sheet;
      }
      inside.level = sheet;
      sheet_path = true;
      open_notice = "the mesh is an open sheet (" + std::to_string(m.boundary_edges) +
                    " boundary edges; it encloses nothing): its sides are told apart by its "
                    "winding number, and the surface the field continues past its boundary is "
                    "not the mesh's (confidence 0)";
    } else {
      MeshGrid shell = level_set_of(m, spec, control);
      if (consistent)
        shell.notices.push_back(
            "the open mesh encloses nothing and bends too much for one side to be told from "
            "the other (its winding number is off by more than 1/4 on " +
            notice_number(100 * sheet_mixed) + " % of its area): it has no inside");
      else
        shell.notices.push_back(notice_number(100 * mixed) +
                                " % of the open mesh's area has triangles wound against their "
                                "neighbours: it has no inside (recalculate its normals)");
      LoadedSource out = level_set_source(std::move(shell), spec, SourceKind::Mesh);
      out.world_from_field = frame;
      return out;
    }
  }
  MeshMeasures measures = measure_mesh(vertices, triangles);
  measures.encloses = !sheet_path;
  const double size = model_size(vertices);
  const double noise = mesh_noise(measures, size);

  // The exact distance's narrow band (signed by the winding number if open), refitted to the
  // mesh (fitted_field.hpp), at half the scale while it strays (thin legs, fingers).
  MeshScales scales = mesh_scales(spec, size, m.longest, measures);
  const FittedField fit = fit_halving(
      scales, finest_scales(size, measures.median_edge), spec, size, noise, control,
      [&](const MeshScales& s, const RunControl& part,
          std::function<bool(const SplineFitReport&)> give_up) {
        return fit_mesh(m, vertices, triangles, s, spec, part, inside, std::move(give_up));
      });

  // The extraction takes the noise as measured (its confidence, its flat and noise-umbilic
  // seeds, the k1 = k2 note): the cap keeps a few-face polyhedron's scale from growing with its
  // corners, but what its fit puts between them (the default cube's rounded corners, the
  // lattice of low-poly Suzanne's cranium) is not known from the mesh.
  LoadedSource out = fitted_source(fit, spec, SourceKind::Mesh, scales.feature, measures.noise,
                                   "the mesh lies", "a smaller --scale keeps them");
  out.world_from_field = frame;
  out.sample_spacing = measures.median_edge;  // the vertices' jitter is white at the edges
  // Farther than the fit's "lost" distance the field's surface is not the mesh's.
  out.input = std::make_shared<InputProximity>(std::move(vertices), triangles,
                                               SplineFitOptions{}.lost_fraction * scales.feature);
  if (!open_notice.empty()) out.notices.push_back(open_notice);
  add_repair_notices(m, out);
  return out;
}

}  // namespace ridges
