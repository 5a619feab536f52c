#include "ridges/field/dense_grid.hpp"

#include <cmath>
#include <string>

#include "ridges/error.hpp"

namespace ridges {

Box grid_field_domain(const DenseGrid& grid, int degree) {
  static const char* const axes[] = {"x", "y", "z"};
  if (degree < kMinFieldDegree || degree > kMaxDegree)
    throw Error("B-spline degree " + std::to_string(degree) + " is out of range " +
                std::to_string(kMinFieldDegree) + ".." + std::to_string(kMaxDegree));
  Box box;
  const double inset = 0.5 * (degree - 1);
  for (int a = 0; a < 3; ++a) {
    if (grid.size[a] < degree + 1)
      throw Error(std::string("grid has ") + std::to_string(grid.size[a]) + " voxels along " +
                  axes[a] + "; a degree " + std::to_string(degree) + " B-spline needs at least " +
                  std::to_string(degree + 1));
    if (!(std::isfinite(grid.spacing[a]) && grid.spacing[a] > 0))
      throw Error(std::string("grid spacing along ") + axes[a] + " must be positive");
    if (!std::isfinite(grid.origin[a]))
      throw Error(std::string("grid origin along ") + axes[a] + " is not finite");
    box.lo[a] = grid.origin[a] + inset * grid.spacing[a];
    box.hi[a] = box.lo[a] + (grid.size[a] - degree) * grid.spacing[a];
  }
  return box;
}

BSplineField make_uniform_field(std::shared_ptr<const CoefficientSource> coefficients, Vec3 spacing,
                                Vec3 origin, int degree) {
  DenseGrid geometry;
  geometry.size = coefficients->size();
  geometry.spacing = spacing;
  geometry.origin = origin;
  const Box box = grid_field_domain(geometry, degree);
  std::array<KnotVector, 3> knots = {
      KnotVector::uniform(degree, geometry.size[0], box.lo.x, box.hi.x),
      KnotVector::uniform(degree, geometry.size[1], box.lo.y, box.hi.y),
      KnotVector::uniform(degree, geometry.size[2], box.lo.z, box.hi.z)};
  return BSplineField(std::move(knots), std::move(coefficients));
}

BSplineField make_grid_field(const DenseGrid& grid, int degree) {
  grid_field_domain(grid, degree);  // validates the geometry before the copy
  return make_uniform_field(std::make_shared<DenseCoefficients>(grid.size, grid.values),
                            grid.spacing, grid.origin, degree);
}

BSplineField make_grid_field(DenseGrid&& grid, int degree) {
  grid_field_domain(grid, degree);
  return make_uniform_field(std::make_shared<DenseCoefficients>(grid.size, std::move(grid.values)),
                            grid.spacing, grid.origin, degree);
}

}  // namespace ridges
