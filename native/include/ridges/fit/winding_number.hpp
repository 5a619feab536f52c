// The generalised winding number of a triangle mesh (Jacobson, Kavan and Sorkine-Hornung 2013,
// "Robust inside-outside segmentation using generalized winding numbers"): the solid angle the
// mesh subtends at a point, over 4 pi. 1 inside a closed, outward-wound mesh and 0 outside; for an
// open mesh it still jumps by 1 across the triangles, and its 1/2 level closes the holes by a
// smooth, minimal-looking cap. That gives open meshes (Suzanne, scans with holes) an inside.
//
// Evaluated as in Barill et al. 2018 ("Fast winding numbers for soups and clouds"): a bounding
// volume hierarchy over the triangles; clusters far from the point (farther than kFarRatio of their
// radius) count by the first two terms of their Taylor series about their centroid (the dipole,
// their area-weighted normal, and its first moment), near ones exactly (Van Oosterom and
// Strackee's solid angle of a triangle).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ridges/vec3.hpp"

namespace ridges {

class WindingNumber {
 public:
  // Triangles index `vertices`; their winding (counter-clockwise seen from outside) gives the sign.
  // Degenerate triangles count nothing. Throws ridges::Error for an index out of range.
  WindingNumber(std::vector<Vec3> vertices,
                const std::vector<std::array<std::int32_t, 3>>& triangles);

  // Thread-safe. Off by up to about 1e-2 near the surface (measured on a meshed ellipsoid; 1.9e-2
  // with the dipole term alone), well inside what telling inside from outside needs.
  double at(Vec3 p) const;

  // The exact sum over every triangle (the reference the tests compare `at` with).
  double exact(Vec3 p) const;

  static constexpr double kFarRatio = 3;

 private:
  struct Node {
    Vec3 lo, hi;                         // bounding box of the triangles
    Vec3 centre;                         // area-weighted centroid
    Vec3 dipole;                         // sum of area * unit normal (half the cross products)
    double moment[3][3] = {};            // sum of area * normal_i * (centroid - centre)_j
    double radius = 0;                   // of the ball around `centre` that holds the triangles
    std::int32_t first = 0, count = 0;   // triangles [first, first + count) when a leaf
    std::int32_t left = -1, right = -1;  // children, -1 for a leaf
  };

  double triangle_angle(std::size_t t, Vec3 p) const;
  std::int32_t build(std::int32_t first, std::int32_t count);

  std::vector<Vec3> vertices_;
  std::vector<std::array<std::int32_t, 3>> triangles_;  // reordered by the hierarchy
  std::vector<Node> nodes_;
};

}  // namespace ridges
