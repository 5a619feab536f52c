#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "distance_smoothing.hpp"
#include "memory_guard.hpp"
#include "mesh_grids.hpp"
#include "ridges/error.hpp"
#include "ridges/readers/source_defaults.hpp"
#include "vdb_field.hpp"
#include "vdb_files.hpp"
#include "vdb_interrupter.hpp"

namespace ridges {

MeshGrid mesh_level_set(const TriangleMesh& mesh, const SourceSpec& spec,
                        const RunControl& control) {
  initialize_openvdb();
  const std::size_t nv = mesh.xyz.size() / 3, nf = mesh.faces.size() / 3;
  if (mesh.xyz.size() % 3 || mesh.faces.size() % 3)
    throw Error("mesh arrays must hold 3 numbers per vertex and 3 indices per triangle");
  if (nv == 0 || nf == 0) throw Error("the mesh is empty (no vertices or no triangles)");
  std::vector<openvdb::Vec3s> points(nv);
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t v = 0; v < nv; ++v) {
    const Vec3 p{mesh.xyz[3 * v], mesh.xyz[3 * v + 1], mesh.xyz[3 * v + 2]};
    if (!is_finite(p)) throw Error("mesh vertex " + std::to_string(v) + " is not finite");
    points[v] = openvdb::Vec3s(mesh.xyz[3 * v], mesh.xyz[3 * v + 1], mesh.xyz[3 * v + 2]);
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  }
  // Triangles: indices checked; degenerate ones (repeated vertex or zero area) dropped.
  std::vector<openvdb::Vec3I> triangles;
  triangles.reserve(nf);
  std::map<std::pair<std::int32_t, std::int32_t>, int> edges;
  double area = 0;
  std::size_t degenerate = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    if (f % 65536 == 0) control.check();
    const std::int32_t* t = &mesh.faces[3 * f];
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= nv)
        throw Error("triangle " + std::to_string(f) + " refers to vertex " + std::to_string(t[k]) +
                    ", but the mesh has " + std::to_string(nv));
    const openvdb::Vec3s e1 = points[t[1]] - points[t[0]], e2 = points[t[2]] - points[t[0]];
    const double a = 0.5 * e1.cross(e2).length();
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || !(a > 0)) {
      ++degenerate;
      continue;
    }
    area += a;
    triangles.emplace_back(t[0], t[1], t[2]);
    for (int k = 0; k < 3; ++k) {
      std::int32_t a0 = t[k], b0 = t[(k + 1) % 3];
      if (a0 > b0) std::swap(a0, b0);
      ++edges[{a0, b0}];
    }
  }
  if (triangles.empty()) throw Error("the mesh has only degenerate triangles");
  bool closed_manifold = true;
  for (const auto& [e, count] : edges) closed_manifold &= count == 2;

  const double longest = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  if (!(longest > 0)) throw Error("the mesh is flat in every direction");
  const double voxel = longest / spec.resolution;
  // Facets much larger than a voxel are geometry to the distance field: their creases would come
  // out as a grid of ridges. The smoothing then spans half the median edge (up to 4 voxels),
  // and the narrow band widens so the filter never reaches its edge.
  std::vector<double> lengths;
  lengths.reserve(edges.size());
  for (const auto& [e, count] : edges)
    lengths.push_back((points[e.first] - points[e.second]).length());
  std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  const double median_edge = lengths[lengths.size() / 2];
  const int width = std::clamp(static_cast<int>(std::lround(0.5 * median_edge / voxel)), 1, 4);
  const float half_width = static_cast<float>(spec.degree + 3 + 4 * (width - 1));
  check_memory(narrow_band_bytes(area, voxel, 2 * half_width),
               "mesh: at this resolution the distance field", "lower --resolution");

  MeshGrid out;
  VdbInterrupter stop(control, "mesh to distance field");
  const openvdb::math::Transform::Ptr xform =
      openvdb::math::Transform::createLinearTransform(voxel);
  if (closed_manifold) {
    out.grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(stop, *xform, points, triangles,
                                                                  half_width);
    out.iso = 0.0;
    const int passes = smoothing_passes(spec, SourceKind::Mesh);
    smooth_distance(*out.grid, passes, width, control);
    if (passes > 0 && width > 1)
      out.notices.push_back("the mesh's edges (median " + std::to_string(median_edge) +
                            ") are longer than a voxel (" + std::to_string(voxel) +
                            "): smoothed over " + std::to_string(width) + " voxels");
  } else {
    out.grid = openvdb::tools::meshToUnsignedDistanceField<openvdb::FloatGrid>(
        stop, *xform, points, triangles, std::vector<openvdb::Vec4I>(), 2 * half_width);
    // Smoothing raises the field's minimum along the mesh; the isovalue keeps clear of it.
    const int passes = smoothing_passes(spec, SourceKind::Mesh);
    smooth_distance(*out.grid, passes, 1, control);
    out.iso = voxel * (1 + passes);
    out.notices.push_back(
        "the mesh is open or not manifold: using the unsigned distance, isovalue " +
        std::to_string(out.iso) + ": ridges lie on a thin shell around it");
  }
  if (degenerate)
    out.notices.push_back(std::to_string(degenerate) + " degenerate triangles were ignored");
  return out;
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
  return level_set_source(mesh_level_set(mesh, spec, control), spec, SourceKind::Mesh);
}

}  // namespace ridges
