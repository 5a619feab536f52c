// An algebraic surface source: a polynomial on a box becomes the single Bezier patch of its degree
// (power-to-Bernstein conversion), exact up to rounding, so it runs through the B-spline machinery.
#pragma once

#include "ridges/box.hpp"
#include "ridges/field/bspline_field.hpp"
#include "ridges/field/polynomial.hpp"

namespace ridges {

// The patch degree along each axis is the polynomial's degree in that variable, raised to at least
// kMinFieldDegree. Throws ridges::Error for a bad box or a degree above kMaxDegree.
BSplineField make_polynomial_field(const Polynomial& polynomial, const Box& box);

}  // namespace ridges
