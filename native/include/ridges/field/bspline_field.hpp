// Tensor-product trivariate B-spline f(x, y, z) = sum c_ijk N_i(x) N_j(y) N_k(z): evaluation of the
// value and all partials to order 4, and Bezier extraction of its knot-span cells.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

#include "ridges/box.hpp"
#include "ridges/field/coefficient_source.hpp"
#include "ridges/field/field_jet.hpp"
#include "ridges/field/knot_vector.hpp"

namespace ridges {

inline constexpr int kMinFieldDegree = 3;
inline constexpr int kDefaultFieldDegree = 5;

// One knot-span cell as a trivariate Bezier patch on `box`: coefficients x fastest,
// (degree[0]+1) * (degree[1]+1) * (degree[2]+1) of them. Their range bounds f on the cell.
struct BezierCell {
  Index3 degree{};
  Box box;
  std::vector<double> coefficients;
  double min = 0, max = 0;
};

class BSplineField {
 public:
  // Throws ridges::Error when a degree is outside kMinFieldDegree..kMaxDegree or the coefficient
  // count of an axis does not match its knot vector.
  BSplineField(std::array<KnotVector, 3> knots,
               std::shared_ptr<const CoefficientSource> coefficients);

  const KnotVector& knots(int axis) const { return knots_[axis]; }
  Index3 degree() const;
  const CoefficientSource& coefficients() const { return *coefficients_; }
  Box domain() const { return domain_; }

  // Value and partials up to max_order (<= 4; higher slots are left 0) at p, which must lie in
  // domain() (a point outside is evaluated at its nearest cell's polynomial).
  FieldJet evaluate(Vec3 p, int max_order = 4) const;
  double value(Vec3 p) const { return evaluate(p, 0).value(); }

  Index3 num_cells() const;
  // The box of a knot-span cell (0 .. num_cells()-1 per axis); throws ridges::Error outside.
  Box cell_box(Index3 cell) const;
  BezierCell bezier_cell(Index3 cell) const;
  // The range of bezier_cell(cell)'s coefficients (min, max), the same to the last bit, without
  // building the cell: what the surface-cell stage asks of hundreds of thousands of cells.
  std::pair<double, double> bezier_range(Index3 cell) const;

 private:
  // The n^3 coefficients from `first` (x fastest, strides sy, sz): in place when dense, else
  // gathered into `block` ((kMaxDegree + 1)^3 doubles).
  const double* cube_at(Index3 first, int n, double* block, std::ptrdiff_t& sy,
                        std::ptrdiff_t& sz) const;

  std::array<KnotVector, 3> knots_;
  std::shared_ptr<const CoefficientSource> coefficients_;
  const std::vector<double>* dense_ = nullptr;  // coefficients_'s array when it has one
  Box domain_;
  // Per axis, the Bezier extraction matrix of every cell ((degree+1)^2 each, row-major),
  // computed once: the surface-cell stage extracts hundreds of thousands of cells.
  std::array<std::vector<double>, 3> extraction_;
};

}  // namespace ridges
