// The isosurface the ridges lie on, as a triangle mesh with its vertices projected onto the
// exact B-spline surface (`ridges extract --surface-mesh`, the add-on's Isosurface). OpenVDB's
// volume-to-mesh does the meshing; no OpenVDB type appears here.
#pragma once

#include <array>
#include <vector>

#include "ridges/extract/surface_cells.hpp"
#include "ridges/surface/surface.hpp"

namespace ridges {

struct SurfaceMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
};

// Samples f - iso at `spacing` over `cells` (the extraction's surface cells), meshes the zero
// level with outward winding, and projects every vertex onto the surface (Newton). Where the
// domain cuts the surface, the mesh ends open at the boundary.
SurfaceMesh isosurface_mesh(const Surface& surface, const SurfaceCells& cells, double spacing);

}  // namespace ridges
