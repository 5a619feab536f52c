#include "ridges/field/polynomial_field.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "ridges/error.hpp"

namespace ridges {

namespace {

double binomial(int n, int k) {
  double r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

// Bernstein coefficients, degree n on [lo, hi], of the monomial x^i: substitute
// x = lo + w u, expand by the binomial theorem, then u^m = sum_r C(r,m)/C(n,m) B_r^n(u).
std::vector<double> monomial_to_bernstein(int i, int n, double lo, double hi) {
  const double w = hi - lo;
  std::vector<double> out(n + 1, 0.0);
  for (int m = 0; m <= i; ++m) {
    const double power_coefficient = binomial(i, m) * std::pow(lo, i - m) * std::pow(w, m);
    for (int r = m; r <= n; ++r) out[r] += power_coefficient * binomial(r, m) / binomial(n, m);
  }
  return out;
}

}  // namespace

BSplineField make_polynomial_field(const Polynomial& polynomial, const Box& box) {
  validate_box(box);
  static const char* const axes[] = {"x", "y", "z"};
  const Exponents d = polynomial.degrees();
  Index3 n;
  for (int a = 0; a < 3; ++a) {
    if (d[a] > kMaxDegree)
      throw Error(std::string("polynomial has degree ") + std::to_string(d[a]) + " in " + axes[a] +
                  "; the highest supported B-spline degree is " + std::to_string(kMaxDegree));
    n[a] = std::max(d[a], kMinFieldDegree);
  }
  const Index3 count{n[0] + 1, n[1] + 1, n[2] + 1};
  std::vector<double> c(static_cast<std::size_t>(count[0]) * count[1] * count[2], 0.0);
  for (const auto& [e, coefficient] : polynomial.terms()) {
    const std::vector<double> bx = monomial_to_bernstein(e[0], n[0], box.lo.x, box.hi.x);
    const std::vector<double> by = monomial_to_bernstein(e[1], n[1], box.lo.y, box.hi.y);
    const std::vector<double> bz = monomial_to_bernstein(e[2], n[2], box.lo.z, box.hi.z);
    for (int k = 0; k < count[2]; ++k)
      for (int j = 0; j < count[1]; ++j)
        for (int i = 0; i < count[0]; ++i)
          c[i + count[0] * (j + count[1] * static_cast<std::size_t>(k))] +=
              coefficient * bx[i] * by[j] * bz[k];
  }
  std::array<KnotVector, 3> knots = {KnotVector::uniform(n[0], count[0], box.lo.x, box.hi.x),
                                     KnotVector::uniform(n[1], count[1], box.lo.y, box.hi.y),
                                     KnotVector::uniform(n[2], count[2], box.lo.z, box.hi.z)};
  for (double v : c)
    if (!std::isfinite(v)) throw Error("polynomial coefficients overflow on this box");
  return BSplineField(std::move(knots), std::make_shared<DenseCoefficients>(count, std::move(c)));
}

}  // namespace ridges
