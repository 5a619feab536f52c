#include "ridges/meshing/isosurface_mesh.hpp"

#include <openvdb/openvdb.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <cmath>

#include "ridges/surface/surface_projection.hpp"

namespace ridges {

SurfaceMesh isosurface_mesh(const Surface& surface, const SurfaceCells& cells, double spacing) {
  openvdb::initialize();
  const BSplineField& f = *surface.field;
  const Box domain = f.domain();
  auto grid = openvdb::FloatGrid::create(static_cast<float>(2 * spacing));
  auto acc = grid->getAccessor();
  // Lattice (i, j, k) sits at domain.lo + h (i, j, k); each retained cell's lattice points and a
  // one-point margin are sampled once.
  for (const Index3& cell : cells.retained) {
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const int span = f.knots(a).cell_span(cell[a]);
      const double c0 = f.knots(a).knots()[span], c1 = f.knots(a).knots()[span + 1];
      lo[a] = static_cast<int>(std::floor((c0 - domain.lo[a]) / spacing)) - 1;
      hi[a] = static_cast<int>(std::ceil((c1 - domain.lo[a]) / spacing)) + 1;
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) {
          const openvdb::Coord c(i, j, k);
          if (acc.isValueOn(c)) continue;
          Vec3 p = domain.lo + spacing * Vec3{double(i), double(j), double(k)};
          if (!domain.contains(p)) continue;
          acc.setValue(c, static_cast<float>(f.value(p) - surface.iso));
        }
  }
  // Unsampled space takes the sign of its sampled neighbours, so only the true surface meshes.
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  openvdb::tools::signedFloodFill(grid->tree());
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid, points, tris, quads, 0.0);
  SurfaceMesh out;
  out.vertices.reserve(points.size());
  for (const openvdb::Vec3s& p : points) {
    const Vec3 x = domain.lo + spacing * Vec3{p.x(), p.y(), p.z()};
    const ProjectionResult r = try_project_to_surface(surface, x);
    out.vertices.push_back(r.point ? *r.point : x);
  }
  for (const openvdb::Vec3I& t : tris)
    out.triangles.push_back(
        {static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
  for (const openvdb::Vec4I& q : quads) {
    out.triangles.push_back(
        {static_cast<int>(q[0]), static_cast<int>(q[1]), static_cast<int>(q[2])});
    out.triangles.push_back(
        {static_cast<int>(q[0]), static_cast<int>(q[2]), static_cast<int>(q[3])});
  }
  return out;
}

}  // namespace ridges
