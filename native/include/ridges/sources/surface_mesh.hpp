// The isosurface the ridges lie on, as a triangle mesh with its vertices projected onto the
// exact B-spline surface (for `ridges extract --surface-mesh FILE.ply`).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "ridges/similarity.hpp"
#include "ridges/surface.hpp"

namespace ridges {

struct SurfaceMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
};

// Samples f - iso at `spacing` over the cells that hold the surface, meshes the zero level with
// OpenVDB's volume-to-mesh, and projects every vertex onto the surface (Newton). Throws
// ridges::Error when there is no surface.
SurfaceMesh isosurface_mesh(const Surface& surface, double spacing);

// ASCII PLY, coordinates as they are.
void write_ply(const SurfaceMesh& mesh, const std::string& path);

}  // namespace ridges
