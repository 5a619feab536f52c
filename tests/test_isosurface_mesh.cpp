// The isosurface mesh (--surface-mesh, the add-on's Isosurface): on the surface, outward
// winding for both interior sides, and open (no shards) where the domain cuts the surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ridges/extract/surface_cells.hpp"
#include "ridges/meshing/isosurface_mesh.hpp"
#include "ridges/run_control.hpp"
#include "support/geometry_support.hpp"

namespace ridges {
namespace {

struct MeshCheck {
  double worst_radius_error = 0, longest_edge = 0;
  int inward = 0, tilted = 0;  // tilted: normal more than 60 degrees off the radial direction
  std::size_t triangles = 0;
  double lowest_z = INFINITY;
};

// A unit sphere's mesh: distance of its vertices from the unit sphere, edge lengths, and how
// many triangles wind inward (normal against the position).
MeshCheck check_unit_sphere(const Surface& s, double spacing) {
  const SurfaceMesh m = isosurface_mesh(s, find_surface_cells(s, RunControl{}), spacing);
  MeshCheck c;
  c.triangles = m.triangles.size();
  for (const Vec3& v : m.vertices) {
    c.worst_radius_error = std::max(c.worst_radius_error, std::abs(norm(v) - 1));
    c.lowest_z = std::min(c.lowest_z, v.z);
  }
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &d = m.vertices[t[2]];
    c.longest_edge = std::max({c.longest_edge, norm(b - a), norm(d - b), norm(a - d)});
    const Vec3 n = cross(b - a, d - a), r = a + b + d;
    if (dot(n, r) < 0) ++c.inward;
    if (dot(n, r) < 0.5 * norm(n) * norm(r)) ++c.tilted;
  }
  return c;
}

TEST(IsosurfaceMesh, OnTheSurfaceAndWoundOutwardForBothInteriors) {
  const double h = 0.05;
  const Box box{{-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5}};
  for (bool above : {false, true}) {
    Surface s = test::polynomial_surface(above ? "1-x^2-y^2-z^2" : "x^2+y^2+z^2-1", box);
    s.interior = above ? Interior::Above : Interior::Below;
    const MeshCheck c = check_unit_sphere(s, h);
    EXPECT_GT(c.triangles, 1000u) << above;
    EXPECT_LT(c.worst_radius_error, 1e-6) << above;
    EXPECT_EQ(c.inward, 0) << above;
    EXPECT_EQ(c.tilted, 0) << above;
    EXPECT_LT(c.longest_edge, 2 * h) << above;
  }
}

// The domain cuts the sphere at z = -0.5 (as a scan's bottom cuts the neck): the mesh ends
// there, open, with no triangle reaching across (the flood fill's signs used to close it
// anywhere, and the projection of those vertices made shards a tenth of the model long).
TEST(IsosurfaceMesh, EndsOpenWhereTheDomainCutsTheSurface) {
  const double h = 0.05;
  for (bool above : {false, true}) {
    Surface s = test::polynomial_surface(above ? "1-x^2-y^2-z^2" : "x^2+y^2+z^2-1",
                                         Box{{-1.5, -1.5, -0.5}, {1.5, 1.5, 1.5}});
    s.interior = above ? Interior::Above : Interior::Below;
    const MeshCheck c = check_unit_sphere(s, h);
    EXPECT_GT(c.triangles, 1000u) << above;
    EXPECT_LT(c.worst_radius_error, 1e-6) << above;
    EXPECT_LT(c.longest_edge, 2 * h) << above;
    EXPECT_EQ(c.inward, 0) << above;
    EXPECT_EQ(c.tilted, 0) << above;  // no flange left of the cap at the cut
    EXPECT_GT(c.lowest_z, -0.5 - 1e-9) << above;
    EXPECT_LT(c.lowest_z, -0.5 + 2 * h) << above;
  }
}

}  // namespace
}  // namespace ridges
