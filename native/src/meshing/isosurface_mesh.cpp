#include "ridges/meshing/isosurface_mesh.hpp"

#include <openvdb/openvdb.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <cmath>
#include <optional>

#include "ridges/surface/surface_projection.hpp"

namespace ridges {

SurfaceMesh isosurface_mesh(const Surface& surface, const SurfaceCells& cells, double spacing) {
  openvdb::initialize();
  const BSplineField& f = *surface.field;
  const Box domain = f.domain();
  auto grid = openvdb::FloatGrid::create(static_cast<float>(2 * spacing));
  auto acc = grid->getAccessor();
  // Negative inside, as OpenVDB's level sets (and its outward winding) expect, for either
  // interior side.
  const double inside = surface.interior == Interior::Above ? -1.0 : 1.0;
  // Lattice (i, j, k) sits at domain.lo + h (i, j, k); each retained cell's lattice points and a
  // one-point margin are sampled once. Points beyond the domain are outside: a surface the
  // domain cuts (a scan's neck) closes there, instead of wherever the flood fill's signs meet,
  // and that cap is dropped below.
  for (const Index3& cell : cells.retained) {
    int lo[3], hi[3];
    const Box box = f.cell_box(cell);
    for (int a = 0; a < 3; ++a) {
      lo[a] = static_cast<int>(std::floor((box.lo[a] - domain.lo[a]) / spacing)) - 1;
      hi[a] = static_cast<int>(std::ceil((box.hi[a] - domain.lo[a]) / spacing)) + 1;
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) {
          const openvdb::Coord c(i, j, k);
          if (acc.isValueOn(c)) continue;
          Vec3 p = domain.lo + spacing * Vec3{double(i), double(j), double(k)};
          acc.setValue(c, domain.contains(p)
                              ? static_cast<float>(inside * (f.value(p) - surface.iso))
                              : static_cast<float>(spacing));
        }
  }
  // Unsampled space takes the sign of its sampled neighbours, so only the true surface meshes.
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  openvdb::tools::signedFloodFill(grid->tree());
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid, points, tris, quads, 0.0);
  // Vertices of the true surface lie within a lattice step of it; the cap at the domain's
  // boundary does not, and its projections would land far away (long shards).
  std::vector<std::optional<Vec3>> on_surface(points.size());
  for (std::size_t v = 0; v < points.size(); ++v) {
    const Vec3 x = domain.lo + spacing * Vec3{points[v].x(), points[v].y(), points[v].z()};
    const ProjectionResult r = try_project_to_surface(surface, x);
    if (r.point && norm(*r.point - x) <= 1.5 * spacing) on_surface[v] = *r.point;
  }
  // Triangles whose corners all project; their vertices only (no loose ones), in order.
  SurfaceMesh out;
  std::vector<int> index(points.size(), -1);
  auto vertex = [&](unsigned v) {
    if (index[v] < 0) {
      index[v] = static_cast<int>(out.vertices.size());
      out.vertices.push_back(*on_surface[v]);
    }
    return index[v];
  };
  // OpenVDB winds a level set's polygons inward (normals toward negative values): reversed.
  auto add = [&](unsigned a, unsigned b, unsigned c) {
    if (on_surface[a] && on_surface[b] && on_surface[c])
      out.triangles.push_back({vertex(a), vertex(c), vertex(b)});
  };
  for (const openvdb::Vec3I& t : tris) add(t[0], t[1], t[2]);
  for (const openvdb::Vec4I& q : quads) {
    add(q[0], q[1], q[2]);
    add(q[0], q[2], q[3]);
  }
  return out;
}

}  // namespace ridges
