// Meshes of known surfaces as a user would bring them: the isosurface of the sampled implicit
// function, triangulated by OpenVDB's volume-to-mesh (vertices where the sampled function
// crosses, not moved onto the surface), optionally moved by a rigid motion.
#pragma once

#include <openvdb/openvdb.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>

#include "ridges/readers/mesh_files.hpp"
#include "support/geometry_support.hpp"

namespace ridges::test {

// f sampled at spacing h on [lo, hi]^3 (interior f < 0), meshed at f = 0, then x -> R x + t.
inline TriangleMesh mesh_implicit(const std::function<double(Vec3)>& f, Vec3 lo, Vec3 hi, double h,
                                  const Rotation& R = {}, Vec3 t = {}) {
  openvdb::initialize();
  openvdb::FloatGrid grid(1.0f);
  auto acc = grid.getAccessor();
  const int n[3] = {static_cast<int>(std::ceil((hi.x - lo.x) / h)) + 2,
                    static_cast<int>(std::ceil((hi.y - lo.y) / h)) + 2,
                    static_cast<int>(std::ceil((hi.z - lo.z) / h)) + 2};
  for (int k = -1; k < n[2]; ++k)
    for (int j = -1; j < n[1]; ++j)
      for (int i = -1; i < n[0]; ++i)
        acc.setValue(openvdb::Coord(i, j, k),
                     static_cast<float>(f({lo.x + i * h, lo.y + j * h, lo.z + k * h})));
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(grid, points, triangles, quads, 0.0);
  TriangleMesh mesh;
  for (const openvdb::Vec3s& p : points) {
    const Vec3 q = R.apply(Vec3{lo.x + p.x() * h, lo.y + p.y() * h, lo.z + p.z() * h}) + t;
    mesh.xyz.insert(mesh.xyz.end(),
                    {static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z)});
  }
  // OpenVDB winds its faces for an interior of f > iso; the readers orient them anyway.
  for (const openvdb::Vec3I& t3 : triangles)
    mesh.faces.insert(mesh.faces.end(),
                      {static_cast<std::int32_t>(t3[0]), static_cast<std::int32_t>(t3[1]),
                       static_cast<std::int32_t>(t3[2])});
  for (const openvdb::Vec4I& q : quads)
    mesh.faces.insert(mesh.faces.end(),
                      {static_cast<std::int32_t>(q[0]), static_cast<std::int32_t>(q[1]),
                       static_cast<std::int32_t>(q[2]), static_cast<std::int32_t>(q[0]),
                       static_cast<std::int32_t>(q[2]), static_cast<std::int32_t>(q[3])});
  return mesh;
}

// x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 meshed with `samples` grid points along its longest side.
inline TriangleMesh meshed_ellipsoid(double a, double b, double c, int samples,
                                     const Rotation& R = {}, Vec3 t = {}) {
  const double h = 2 * std::max({a, b, c}) / samples;
  const Vec3 m{a + 2 * h, b + 2 * h, c + 2 * h};
  return mesh_implicit(
      [&](Vec3 p) { return p.x * p.x / (a * a) + p.y * p.y / (b * b) + p.z * p.z / (c * c) - 1; },
      -m, m, h, R, t);
}

// A UV sphere as Blender makes it (`segments` around, `rings` from pole to pole; quads split in
// two) scaled to x^2/a^2 + y^2/b^2 + z^2/c^2 = 1: vertices on the surface, exact to floats.
inline TriangleMesh uv_ellipsoid(double a, double b, double c, int segments, int rings) {
  TriangleMesh mesh;
  auto vertex = [&](double theta, double phi) {
    mesh.xyz.insert(mesh.xyz.end(), {static_cast<float>(a * std::sin(theta) * std::cos(phi)),
                                     static_cast<float>(b * std::sin(theta) * std::sin(phi)),
                                     static_cast<float>(c * std::cos(theta))});
  };
  const double pi = std::acos(-1.0);
  vertex(0, 0);
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) vertex(pi * r / rings, 2 * pi * s / segments);
  vertex(pi, 0);
  const auto at = [&](int r, int s) { return 1 + (r - 1) * segments + s % segments; };
  const std::int32_t last = 1 + (rings - 1) * segments;
  for (int s = 0; s < segments; ++s)
    mesh.faces.insert(mesh.faces.end(), {0, at(1, s), at(1, s + 1)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s)
      mesh.faces.insert(mesh.faces.end(), {at(r, s), at(r + 1, s), at(r + 1, s + 1), at(r, s),
                                           at(r + 1, s + 1), at(r, s + 1)});
  for (int s = 0; s < segments; ++s)
    mesh.faces.insert(mesh.faces.end(), {last, at(rings - 1, s + 1), at(rings - 1, s)});
  return mesh;
}

// A mesh's triangles as index triples (vertices_of gives its vertices).
inline std::vector<std::array<std::int32_t, 3>> triangles_of(const TriangleMesh& m) {
  std::vector<std::array<std::int32_t, 3>> t(m.faces.size() / 3);
  for (std::size_t i = 0; i < t.size(); ++i)
    t[i] = {m.faces[3 * i], m.faces[3 * i + 1], m.faces[3 * i + 2]};
  return t;
}

}  // namespace ridges::test
