#include "ridges/field/knot_vector.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "ridges/cpu_clones.hpp"
#include "ridges/error.hpp"

namespace ridges {

namespace {

// Bezier extraction in precision T (see KnotVector::bezier_extraction).
template <typename T>
std::vector<T> extraction_matrix(const std::vector<double>& U, int p, int span) {
  // Bernstein coefficient j of the span's polynomial is its blossom at
  // (t_s, ..., t_s [p-j times], t_{s+1}, ..., t_{s+1} [j times]); de Boor's algorithm with one
  // blossom argument per level evaluates it. Running it on unit vectors gives the matrix.
  std::vector<T> matrix((p + 1) * (p + 1));
  for (int j = 0; j <= p; ++j) {
    for (int i = 0; i <= p; ++i) {
      T d[kMaxDegree + 1];
      for (int q = 0; q <= p; ++q) d[q] = (q == i) ? T(1) : T(0);
      for (int r = 1; r <= p; ++r) {
        const T arg = (r <= p - j) ? U[span] : U[span + 1];
        for (int q = p; q >= r; --q) {
          const int k = span - p + q;  // global coefficient index of d[q]
          const T alpha = (arg - T(U[k])) / (T(U[k + p + 1 - r]) - T(U[k]));
          d[q] = (T(1) - alpha) * d[q - 1] + alpha * d[q];
        }
      }
      matrix[j * (p + 1) + i] = d[p];
    }
  }
  return matrix;
}

}  // namespace

KnotVector::KnotVector(int degree, std::vector<double> knots)
    : degree_(degree), knots_(std::move(knots)) {
  if (degree_ < 1 || degree_ > kMaxDegree)
    throw Error("B-spline degree " + std::to_string(degree_) + " is out of range 1.." +
                std::to_string(kMaxDegree));
  const int p = degree_;
  const int m = static_cast<int>(knots_.size());
  if (m < 2 * (p + 1))
    throw Error("knot vector of degree " + std::to_string(p) + " needs at least " +
                std::to_string(2 * (p + 1)) + " knots, got " + std::to_string(m));
  for (int i = 0; i < m; ++i) {
    if (!std::isfinite(knots_[i])) throw Error("knot " + std::to_string(i) + " is not finite");
    if (i > 0 && knots_[i] < knots_[i - 1])
      throw Error("knots must be non-decreasing (knot " + std::to_string(i) + ")");
  }
  for (int i = 1; i <= p; ++i)
    if (knots_[i] != knots_[0] || knots_[m - 1 - i] != knots_[m - 1])
      throw Error("knot vector must be clamped: its first and last " + std::to_string(p + 1) +
                  " knots must be equal");
  const int n = num_coefficients();
  for (int s = p; s < n; ++s)
    if (knots_[s] < knots_[s + 1]) cell_spans_.push_back(s);
  if (cell_spans_.empty()) throw Error("knot vector has no span of positive length");
  // An interior knot repeated more than p times would make the field discontinuous.
  for (int i = p + 1, run = 1; i < m - p - 1; ++i) {
    run = (knots_[i] == knots_[i - 1] && i - 1 > p) ? run + 1 : 1;
    if (run > p && knots_[i] != knots_[m - 1])
      throw Error("interior knot " + std::to_string(knots_[i]) + " repeats more than " +
                  std::to_string(p) + " times");
  }
  build_cell_polynomials();
  const double width = knots_[cell_spans_[0] + 1] - knots_[cell_spans_[0]];
  bool uniform = true;
  for (int s : cell_spans_)
    uniform &= std::abs(knots_[s + 1] - knots_[s] - width) <= 1e-6 * width;  // a guess only
  if (uniform) uniform_inverse_width_ = 1 / width;
}

void KnotVector::build_cell_polynomials() {
  // Bernstein B_r^p(t) = sum_{m >= r} C(p, r) C(p - r, m - r) (-1)^(m - r) t^m; the extraction
  // matrix gives each basis function's Bernstein coefficients on the cell. Built in long double
  // so the stored doubles are (nearly) correctly rounded.
  using Long = long double;
  const int p = degree_, n = p + 1;
  auto choose = [](int a, int b) {
    Long r = 1;
    for (int i = 1; i <= b; ++i) r = r * (a - b + i) / i;
    return r;
  };
  cell_polynomials_.assign(static_cast<std::size_t>(num_cells()) * (kMaxDerivative + 1) * n * n,
                           0.0);
  for (int cell = 0; cell < num_cells(); ++cell) {
    const int s = cell_spans_[cell];
    const std::vector<Long> extraction = extraction_matrix<Long>(knots_, p, s);
    const Long width = Long(knots_[s + 1]) - Long(knots_[s]);
    double* poly =
        cell_polynomials_.data() + static_cast<std::size_t>(cell) * (kMaxDerivative + 1) * n * n;
    for (int j = 0; j < n; ++j) {
      Long c01[kMaxDegree + 1];  // coefficients in t in [0, 1]
      for (int m = 0; m < n; ++m) {
        c01[m] = 0;
        for (int r = 0; r <= m; ++r)
          c01[m] += extraction[r * n + j] * choose(p, r) * choose(p - r, m - r) *
                    ((m - r) % 2 ? -1.0L : 1.0L);
      }
      // Re-expand in the centred coordinate s = 2t - 1 in [-1, 1] (t^m = ((1 + s) / 2)^m), then
      // differentiate: d/du of sum c_q s^q is sum (q + 1) c_{q+1} s^q * 2 / width.
      Long centred[KnotVector::kMaxDerivative + 1][kMaxDegree + 1] = {};
      for (int q = 0; q < n; ++q)
        for (int m = q; m < n; ++m) centred[0][q] += c01[m] * choose(m, q) / std::ldexp(1.0L, m);
      for (int k = 1; k <= kMaxDerivative; ++k)
        for (int q = 0; q + 1 < n; ++q) centred[k][q] = (q + 1) * centred[k - 1][q + 1] * 2 / width;
      for (int k = 0; k <= kMaxDerivative; ++k)
        for (int q = 0; q < n; ++q) poly[(k * n + q) * n + j] = static_cast<double>(centred[k][q]);
    }
  }
}

KnotVector KnotVector::uniform(int degree, int num_coefficients, double lo, double hi) {
  if (num_coefficients < degree + 1)
    throw Error("a degree " + std::to_string(degree) + " B-spline needs at least " +
                std::to_string(degree + 1) + " coefficients per axis, got " +
                std::to_string(num_coefficients));
  if (!(hi > lo)) throw Error("uniform knot vector needs hi > lo");
  const int spans = num_coefficients - degree;
  std::vector<double> knots;
  knots.reserve(num_coefficients + degree + 1);
  for (int i = 0; i < degree; ++i) knots.push_back(lo);
  for (int i = 0; i <= spans; ++i)
    knots.push_back(i == spans ? hi : lo + (hi - lo) * static_cast<double>(i) / spans);
  for (int i = 0; i < degree; ++i) knots.push_back(hi);
  return KnotVector(degree, std::move(knots));
}

int KnotVector::find_cell(double u) const {
  const int last = num_cells() - 1;
  if (uniform_inverse_width_ > 0) {
    // A guess from the uniform width, moved where rounding put it off: the same cell as the
    // search below (first cell whose right end exceeds u; the last beyond hi), except NaN (0).
    const double g = (u - lo()) * uniform_inverse_width_;
    int c = g > 0 ? (g < last ? static_cast<int>(g) : last) : 0;  // NaN: 0
    while (c > 0 && u < knots_[cell_spans_[c]]) --c;
    while (c < last && u >= knots_[cell_spans_[c] + 1]) ++c;
    return c;
  }
  // First cell whose right end exceeds u.
  auto it = std::upper_bound(cell_spans_.begin(), cell_spans_.end(), u,
                             [this](double value, int s) { return value < knots_[s + 1]; });
  if (it == cell_spans_.end()) return last;
  return static_cast<int>(it - cell_spans_.begin());
}

// One instantiation per basis size, so the loops have fixed bounds (evaluation calls this
// three times per point; it was 13 % of a CT head's run with run-time bounds).
template <int N>
inline __attribute__((always_inline)) void KnotVector::basis_derivatives_n(int cell, double u,
                                                                           int max_order,
                                                                           double* out) const {
  const int s = cell_spans_[cell];
  const double t = (2.0 * u - knots_[s] - knots_[s + 1]) / (knots_[s + 1] - knots_[s]);
  double powers[N];
  powers[0] = 1.0;
  for (int m = 1; m < N; ++m) powers[m] = powers[m - 1] * t;
  const double* poly =
      cell_polynomials_.data() + static_cast<std::size_t>(cell) * (kMaxDerivative + 1) * N * N;
  // Rows of the N basis functions per power (contiguous), summed in increasing power.
  for (int k = 0; k <= max_order; ++k) {
    double sum[N] = {};
    for (int m = 0; m < N - k; ++m) {
      const double* row = poly + (k * N + m) * N;
      for (int j = 0; j < N; ++j) sum[j] += row[j] * powers[m];
    }
    for (int j = 0; j < N; ++j) out[k * N + j] = sum[j];
  }
}

RIDGES_CPU_CLONES void KnotVector::basis_derivatives(int cell, double u, int max_order,
                                                     double* out) const {
  switch (degree_ + 1) {
    case 2:
      return basis_derivatives_n<2>(cell, u, max_order, out);
    case 3:
      return basis_derivatives_n<3>(cell, u, max_order, out);
    case 4:
      return basis_derivatives_n<4>(cell, u, max_order, out);
    case 5:
      return basis_derivatives_n<5>(cell, u, max_order, out);
    case 6:
      return basis_derivatives_n<6>(cell, u, max_order, out);
    case 7:
      return basis_derivatives_n<7>(cell, u, max_order, out);
    default:
      return basis_derivatives_n<kMaxDegree + 1>(cell, u, max_order, out);
  }
}

std::vector<double> KnotVector::bezier_extraction(int span) const {
  return extraction_matrix<double>(knots_, degree_, span);
}

}  // namespace ridges
