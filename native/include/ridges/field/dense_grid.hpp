// A voxel grid source: the voxel values become the coefficients of a uniform clamped B-spline.
#pragma once

#include <vector>

#include "ridges/box.hpp"
#include "ridges/field/bspline_field.hpp"

namespace ridges {

struct DenseGrid {
  Index3 size{};               // voxels along x, y, z
  Vec3 spacing{1, 1, 1};       // distance between voxel centres
  Vec3 origin{0, 0, 0};        // centre of voxel (0, 0, 0)
  std::vector<double> values;  // x fastest
};

// Knots are spaced exactly one voxel apart, so away from the clamped ends the coefficient of
// voxel i sits (as Greville abscissa) at its own centre, origin + i * spacing, and the field is
// the grid low-pass filtered by the B-spline kernel. The domain is therefore inset by
// (degree-1)/2 voxels on each side. Throws ridges::Error for too small a grid, bad spacing, NaN.
BSplineField make_grid_field(const DenseGrid& grid, int degree = kDefaultFieldDegree);
// The same, taking the values over instead of copying them (a volume is then held once).
BSplineField make_grid_field(DenseGrid&& grid, int degree = kDefaultFieldDegree);

// The same for any coefficient store laid out as a uniform grid: coefficient (0, 0, 0) sits at
// `origin`, neighbours `spacing` apart.
BSplineField make_uniform_field(std::shared_ptr<const CoefficientSource> coefficients, Vec3 spacing,
                                Vec3 origin, int degree = kDefaultFieldDegree);

// The domain make_grid_field gives a grid of that geometry.
Box grid_field_domain(const DenseGrid& grid, int degree = kDefaultFieldDegree);

}  // namespace ridges
