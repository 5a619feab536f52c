// Oriented samples of a triangle mesh for fit_spline: points on a barycentric lattice of each
// triangle, no more than `spacing` apart, with normals interpolated from corner normals that
// average only the faces on the same side of a crease (so a cube's faces keep their own normal
// and a finely meshed sphere gets smooth ones).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ridges/fit/spline_fit.hpp"

namespace ridges {

struct MeshSamplingOptions {
  double spacing = 1;          // largest distance between neighbouring samples of a triangle
  double crease_degrees = 45;  // faces meeting at a sharper angle do not share corner normals
};

// Normals follow the triangles' winding (counter-clockwise seen from outside points outward);
// the caller orients them if the winding is unknown. Degenerate triangles give no samples.
// Throws ridges::Error if the samples would not fit in memory.
std::vector<FitSample> sample_mesh(const std::vector<Vec3>& vertices,
                                   const std::vector<std::array<std::int32_t, 3>>& triangles,
                                   const MeshSamplingOptions& options);

}  // namespace ridges
