// The frame a mesh's field is fitted in (fit/mesh_frame.hpp): it must turn and move with the
// mesh, and line up with what a tensor-product grid represents best.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ridges/fit/mesh_frame.hpp"
#include "support/geometry_support.hpp"
#include "support/meshed_surfaces.hpp"

namespace ridges {
namespace {

struct Arrays {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::int32_t, 3>> triangles;
};

Arrays arrays_of(const TriangleMesh& m) {
  return {vertices_of(m), test::triangles_of(m)};
}

Vec3 axis(const MeshFrame& f, int c) {
  const auto& R = f.world_from_frame.R;
  return {R[0][c], R[1][c], R[2][c]};
}

// An ellipsoid bent out of every symmetry, so that the frame has a single answer.
Arrays lopsided(const test::Rotation& R = {}, Vec3 t = {}) {
  Arrays a = arrays_of(test::meshed_ellipsoid(3, 2, 1, 40));
  for (Vec3& p : a.vertices)
    p = R.apply(Vec3{p.x + 0.1 * p.y * p.y, p.y + 0.15 * p.z * p.z, p.z + 0.1 * p.x}) + t;
  return a;
}

TEST(MeshFrame, TurnsAndMovesWithTheMesh) {
  const Arrays plain = lopsided();
  const MeshFrame a = mesh_frame(plain.vertices, plain.triangles);
  std::mt19937_64 rng(19);
  for (int trial = 0; trial < 4; ++trial) {
    const test::Rotation R = test::random_rotation(rng);
    const Vec3 t{1.5 * trial - 2, 0.7, 3.1 - trial};
    const Arrays moved = lopsided(R, t);
    const MeshFrame b = mesh_frame(moved.vertices, moved.triangles);
    // The same axes, in the same order and with the same signs, turned: the field's grid is the
    // same, not just the same up to a permutation (its sums would run in another order).
    for (int c = 0; c < 3; ++c)
      EXPECT_LT(norm(axis(b, c) - R.apply(axis(a, c))), 1e-9) << trial << " axis " << c;
    EXPECT_LT(norm(b.world_from_frame.t - (R.apply(a.world_from_frame.t) + t)), 1e-9) << trial;
    EXPECT_NEAR(b.alignment, a.alignment, 1e-12);
  }
}

// Every normal of a box lies along one of its edges: the frame is the box's, alignment 1.
TEST(MeshFrame, BoxGivesItsFaceNormals) {
  std::mt19937_64 rng(23);
  const test::Rotation R = test::random_rotation(rng);
  const Arrays box = arrays_of(test::mesh_implicit(
      [](Vec3 p) {
        return std::max({std::abs(p.x) - 1.5, std::abs(p.y) - 1.0, std::abs(p.z) - 0.6});
      },
      {-2, -1.5, -1}, {2, 1.5, 1}, 0.1, R, {0.2, -0.4, 1.0}));
  const MeshFrame f = mesh_frame(box.vertices, box.triangles);
  EXPECT_GT(f.alignment, 0.9);  // 0.93: the meshed box's edges and corners are bevelled
  for (int c = 0; c < 3; ++c) {
    // Longest side first (the second moments order the axes).
    const Vec3 edge = R.apply(c == 0 ? Vec3{1, 0, 0} : c == 1 ? Vec3{0, 1, 0} : Vec3{0, 0, 1});
    EXPECT_NEAR(std::abs(dot(axis(f, c), edge)), 1.0, 1e-6) << c;
  }
  EXPECT_LT(norm(f.world_from_frame.t - Vec3{0.2, -0.4, 1.0}), 1e-3);
}

// An ellipsoid's normals gather along its axes: the frame is the ellipsoid's own.
TEST(MeshFrame, MeshedEllipsoidGivesItsAxes) {
  std::mt19937_64 rng(29);
  const test::Rotation R = test::random_rotation(rng);
  const Arrays e = arrays_of(test::meshed_ellipsoid(3, 2, 1, 60, R, {1, 2, 3}));
  const MeshFrame f = mesh_frame(e.vertices, e.triangles);
  for (int c = 0; c < 3; ++c) {
    const Vec3 semi = R.apply(c == 0 ? Vec3{1, 0, 0} : c == 1 ? Vec3{0, 1, 0} : Vec3{0, 0, 1});
    EXPECT_NEAR(std::abs(dot(axis(f, c), semi)), 1.0, 1e-6) << c;
  }
}

}  // namespace
}  // namespace ridges
