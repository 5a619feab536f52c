// A clamped B-spline knot vector of one axis: span lookup, basis functions with derivatives, and
// Bezier extraction of a span (the algorithms of Piegl & Tiller, The NURBS Book, ch. 2 and 5).
#pragma once

#include <vector>

namespace ridges {

inline constexpr int kMaxDegree = 7;

class KnotVector {
 public:
  // knots: non-decreasing, clamped (first and last degree+1 knots equal), at least one non-empty
  // span. Throws ridges::Error otherwise.
  KnotVector(int degree, std::vector<double> knots);

  // Clamped uniform knot vector with `num_coefficients` coefficients on [lo, hi].
  static KnotVector uniform(int degree, int num_coefficients, double lo, double hi);

  int degree() const { return degree_; }
  int num_coefficients() const { return static_cast<int>(knots_.size()) - degree_ - 1; }
  const std::vector<double>& knots() const { return knots_; }
  double lo() const { return knots_[degree_]; }
  double hi() const { return knots_[knots_.size() - degree_ - 1]; }

  // Non-empty spans ("cells"), numbered 0 .. num_cells()-1 from lo to hi.
  int num_cells() const { return static_cast<int>(cell_spans_.size()); }
  // Knot index s of a cell: the cell is [knots[s], knots[s+1]), coefficients s-p .. s act on it.
  int cell_span(int cell) const { return cell_spans_[cell]; }
  // Cell that contains u; u outside [lo, hi] maps to the first or last cell.
  int find_cell(double u) const;

  // Highest derivative order basis_derivatives() returns.
  static constexpr int kMaxDerivative = 4;

  // Values and derivatives up to order `max_order` (<= kMaxDerivative) of the degree+1 basis
  // functions that act on cell `cell` at u: out[k * (degree+1) + j] = d^k/du^k N_{s-degree+j}(u)
  // with s = cell_span(cell).
  void basis_derivatives(int cell, double u, int max_order, double* out) const;

  // Bezier extraction of a span: out[j * (degree+1) + i] is the weight of coefficient
  // span-degree+i in Bernstein coefficient j of the span's polynomial.
  std::vector<double> bezier_extraction(int span) const;

 private:
  void build_cell_polynomials();
  template <int N>
  void basis_derivatives_n(int cell, double u, int max_order, double* out) const;

  int degree_;
  std::vector<double> knots_;
  std::vector<int> cell_spans_;
  // 1 / cell width when every cell is about as wide as the first (uniform knots, as every grid
  // the tool makes has): find_cell then guesses the cell and corrects the guess instead of a
  // binary search. 0 otherwise.
  double uniform_inverse_width_ = 0;
  // Per cell, the basis functions and their derivatives as polynomials in the cell's centred
  // coordinate s = (2u - t_s - t_{s+1}) / (t_{s+1} - t_s) in [-1, 1]: [cell][k][m][j] is the
  // coefficient of s^m in d^k/du^k N_{s-degree+j}. Built once from the Bezier extraction, so an
  // evaluation is a few dot products instead of the Cox-de Boor recursion.
  std::vector<double> cell_polynomials_;
};

}  // namespace ridges
