// B-spline basis and field: partition of unity, derivatives against finite differences, exact
// reproduction of polynomials (Marsden's identity, non-uniform knots), Bezier extraction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "ridges/error.hpp"
#include "ridges/field/bspline_field.hpp"
#include "ridges/field/polynomial.hpp"
#include "support/gathered_coefficients.hpp"

namespace ridges {
namespace {

// Clamped knots on [0, 1] with interior knots jittered +-30% of their spacing off a uniform grid.
KnotVector random_knots(std::mt19937_64& rng, int degree, int n) {
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  const int spans = n - degree;
  std::vector<double> knots(degree + 1, 0.0);
  for (int i = 1; i < spans; ++i) knots.push_back((i + jitter(rng)) / spans);
  knots.insert(knots.end(), degree + 1, 1.0);
  return KnotVector(degree, knots);
}

BSplineField random_field(std::mt19937_64& rng, Index3 degree, Index3 n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> c(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
  for (double& v : c) v = u(rng);
  return BSplineField({random_knots(rng, degree[0], n[0]), random_knots(rng, degree[1], n[1]),
                       random_knots(rng, degree[2], n[2])},
                      std::make_shared<DenseCoefficients>(n, c));
}

// One field of random coefficients on `knots`, twice: read in place (dense) and through a
// store that only gathers (as a sparse VDB tree's).
std::pair<BSplineField, BSplineField> dense_and_gathered(std::mt19937_64& rng,
                                                         const std::array<KnotVector, 3>& knots) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Index3 n{knots[0].num_coefficients(), knots[1].num_coefficients(),
                 knots[2].num_coefficients()};
  std::vector<double> c(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
  for (double& v : c) v = u(rng);
  const auto dense = std::make_shared<DenseCoefficients>(n, c);
  return {BSplineField(knots, dense),
          BSplineField(knots, std::make_shared<test::GatheredCoefficients>(dense))};
}

double distance_to_knot(const KnotVector& kv, double u) {
  double d = 1e300;
  for (double t : kv.knots()) d = std::min(d, std::abs(t - u));
  return d;
}

TEST(KnotVector, BasisIsAPartitionOfUnityWithZeroDerivativeSums) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int p = 1; p <= kMaxDegree; ++p) {
    const KnotVector kv = random_knots(rng, p, p + 9);
    for (int trial = 0; trial < 50; ++trial) {
      const double x = u(rng);
      std::vector<double> ders((4 + 1) * (p + 1));
      kv.basis_derivatives(kv.find_cell(x), x, 4, ders.data());
      for (int k = 0; k <= 4; ++k) {
        double sum = 0, scale = 0;
        for (int j = 0; j <= p; ++j) {
          sum += ders[k * (p + 1) + j];
          scale += std::abs(ders[k * (p + 1) + j]);
          if (k == 0) {
            EXPECT_GE(ders[j], -1e-15);
          }
        }
        EXPECT_NEAR(sum, k == 0 ? 1.0 : 0.0, 1e-13 * (1 + scale)) << "p=" << p << " k=" << k;
      }
    }
  }
}

// The textbook Cox-de Boor recursion, right-continuous, for one basis function.
double cox_de_boor(const std::vector<double>& t, int i, int p, double u) {
  if (p == 0) return (t[i] <= u && u < t[i + 1]) ? 1.0 : 0.0;
  double left = 0, right = 0;
  if (t[i + p] > t[i]) left = (u - t[i]) / (t[i + p] - t[i]) * cox_de_boor(t, i, p - 1, u);
  if (t[i + p + 1] > t[i + 1])
    right = (t[i + p + 1] - u) / (t[i + p + 1] - t[i + 1]) * cox_de_boor(t, i + 1, p - 1, u);
  return left + right;
}

TEST(KnotVector, BasisValuesMatchTheCoxDeBoorRecursion) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 0.999999);
  for (int p = 1; p <= kMaxDegree; ++p) {
    const KnotVector kv = random_knots(rng, p, p + 7);
    for (int trial = 0; trial < 30; ++trial) {
      const double x = u(rng);
      const int cell = kv.find_cell(x);
      std::vector<double> ders(5 * (p + 1));
      kv.basis_derivatives(cell, x, 4, ders.data());
      for (int j = 0; j <= p; ++j)
        EXPECT_NEAR(ders[j], cox_de_boor(kv.knots(), kv.cell_span(cell) - p + j, p, x), 1e-13);
    }
  }
}

TEST(KnotVector, UniformKnotsFindTheCellTheDefinitionGives) {
  // find_cell guesses the cell of uniform knots; it must agree with the definition (the first
  // cell whose right end exceeds u, the last beyond hi) on knots, next to them and outside.
  std::mt19937_64 rng(11);
  for (int p = 1; p <= kMaxDegree; ++p)
    for (double lo : {0.0, -3.7, 1e5}) {
      const KnotVector kv = KnotVector::uniform(p, p + 13, lo, lo + 2.9);
      auto definition = [&](double u) {
        for (int c = 0; c < kv.num_cells(); ++c)
          if (u < kv.knots()[kv.cell_span(c) + 1]) return c;
        return kv.num_cells() - 1;
      };
      std::vector<double> us;
      std::uniform_real_distribution<double> any(lo - 1, lo + 4);
      for (int i = 0; i < 200; ++i) us.push_back(any(rng));
      for (double t : kv.knots())
        for (double u : {t, std::nextafter(t, -1e300), std::nextafter(t, 1e300)}) us.push_back(u);
      for (double u : us) EXPECT_EQ(kv.find_cell(u), definition(u)) << "degree " << p << " u " << u;
      EXPECT_EQ(kv.find_cell(INFINITY), kv.num_cells() - 1);
      EXPECT_EQ(kv.find_cell(-INFINITY), 0);
      const int nan_cell = kv.find_cell(NAN);  // any cell, but a cell
      EXPECT_TRUE(nan_cell >= 0 && nan_cell < kv.num_cells());
    }
}

TEST(KnotVector, RejectsBadKnots) {
  EXPECT_THROW(KnotVector(3, {0, 0, 0, 1, 1, 1, 1}), Error);               // not clamped at start
  EXPECT_THROW(KnotVector(3, {0, 0, 0, 0, 0.7, 0.5, 1, 1, 1, 1}), Error);  // decreasing
  EXPECT_THROW(KnotVector(8, std::vector<double>(18, 0.0)), Error);        // degree out of range
  EXPECT_THROW(KnotVector(3, {0, 0, 0, 0, 0, 0, 0, 0}), Error);            // no span
  EXPECT_THROW(KnotVector(3, {0, 0, 0, 0, 0.5, 0.5, 0.5, 0.5, 1, 1, 1, 1}), Error);
  EXPECT_NO_THROW(KnotVector(3, {0, 0, 0, 0, 0.5, 0.5, 0.5, 1, 1, 1, 1}));
}

TEST(BSplineField, ConstantCoefficientsGiveOneAndZeroDerivatives) {
  std::mt19937_64 rng(2);
  const Index3 n{9, 8, 10};
  BSplineField f(
      {random_knots(rng, 5, n[0]), random_knots(rng, 4, n[1]), random_knots(rng, 3, n[2])},
      std::make_shared<DenseCoefficients>(n, std::vector<double>(9 * 8 * 10, 1.0)));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const FieldJet j = f.evaluate({u(rng), u(rng), u(rng)});
    EXPECT_NEAR(j.value(), 1.0, 1e-13);
    for (int i = 1; i < kJetSize; ++i) EXPECT_NEAR(j.d[i], 0.0, 1e-8);
  }
}

TEST(BSplineField, EveryDerivativeToOrderFourMatchesFiniteDifferences) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Index3 degrees[] = {{5, 5, 5}, {3, 4, 5}, {7, 6, 3}};
  for (const Index3& degree : degrees) {
    const BSplineField f = random_field(rng, degree, {degree[0] + 5, degree[1] + 4, degree[2] + 6});
    const double h = 1e-4;
    int checked = 0;
    for (int trial = 0; trial < 40; ++trial) {
      const Vec3 x{u(rng), u(rng), u(rng)};
      bool near_knot = false;
      for (int a = 0; a < 3; ++a) near_knot |= distance_to_knot(f.knots(a), x[a]) < 3 * h;
      if (near_knot) continue;
      const FieldJet exact = f.evaluate(x);
      for (int order = 1; order <= 4; ++order)
        for (int a = 0; a <= order; ++a)
          for (int b = 0; a + b <= order; ++b) {
            const int e[3] = {a, b, order - a - b};
            const int axis = e[0] > 0 ? 0 : (e[1] > 0 ? 1 : 2);
            int lower[3] = {e[0], e[1], e[2]};
            --lower[axis];
            // Fourth-order central difference of the partial one order lower.
            auto lower_partial = [&](double offset) {
              Vec3 y = x;
              y[axis] += offset;
              return f.evaluate(y)(lower[0], lower[1], lower[2]);
            };
            const double fd = (-lower_partial(2 * h) + 8 * lower_partial(h) -
                               8 * lower_partial(-h) + lower_partial(-2 * h)) /
                              (12 * h);
            const double value = exact(e[0], e[1], e[2]);
            const double scale =
                1 + std::abs(value) + std::abs(exact(lower[0], lower[1], lower[2]));
            EXPECT_NEAR(fd, value, 1e-7 * scale) << "degree " << degree[0] << degree[1] << degree[2]
                                                 << " partial " << e[0] << e[1] << e[2];
            ++checked;
          }
    }
    EXPECT_GT(checked, 500);
  }
}

// Coefficient of B_i (degree p, knots t) for u^m: the blossom of u^m at t_{i+1} .. t_{i+p},
// which is the elementary symmetric polynomial e_m of those knots over C(p, m).
double marsden(const KnotVector& kv, int i, int m) {
  const int p = kv.degree();
  std::vector<double> e(p + 1, 0.0);
  e[0] = 1.0;
  for (int r = 1; r <= p; ++r) {
    const double t = kv.knots()[i + r];
    for (int k = r; k >= 1; --k) e[k] += t * e[k - 1];
  }
  double choose = 1;
  for (int k = 1; k <= m; ++k) choose = choose * (p - m + k) / k;
  return e[m] / choose;
}

TEST(BSplineField, ReproducesPolynomialsUpToItsDegreeOnNonUniformKnots) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0), coef(-2.0, 2.0);
  const Index3 degree{5, 4, 3};
  const Index3 n{11, 9, 8};
  const std::array<KnotVector, 3> kv = {random_knots(rng, degree[0], n[0]),
                                        random_knots(rng, degree[1], n[1]),
                                        random_knots(rng, degree[2], n[2])};
  // A random polynomial with every monomial the spline space holds.
  Polynomial poly;
  for (int i = 0; i <= degree[0]; ++i)
    for (int j = 0; j <= degree[1]; ++j)
      for (int k = 0; k <= degree[2]; ++k)
        poly = poly + (Polynomial::variable(0).power(i) * Polynomial::variable(1).power(j) *
                       Polynomial::variable(2).power(k))
                          .scaled(coef(rng));
  std::vector<double> c(static_cast<std::size_t>(n[0]) * n[1] * n[2], 0.0);
  for (const auto& [e, value] : poly.terms())
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i)
          c[i + n[0] * (j + n[1] * k)] +=
              value * marsden(kv[0], i, e[0]) * marsden(kv[1], j, e[1]) * marsden(kv[2], k, e[2]);
  const BSplineField f(kv, std::make_shared<DenseCoefficients>(n, c));
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 x{u(rng), u(rng), u(rng)};
    const FieldJet jet = f.evaluate(x);
    for (int a = 0; a <= 4; ++a)
      for (int b = 0; a + b <= 4; ++b)
        for (int cz = 0; a + b + cz <= 4; ++cz) {
          const double exact = poly.derivative(x, {a, b, cz});
          EXPECT_NEAR(jet(a, b, cz), exact, 1e-11 * (1 + std::abs(exact)))
              << "partial " << a << b << cz;
        }
  }
}

// Trivariate Bernstein evaluation written out from the definition.
double bernstein(int n, int i, double t) {
  double choose = 1;
  for (int k = 1; k <= i; ++k) choose = choose * (n - i + k) / k;
  return choose * std::pow(t, i) * std::pow(1 - t, n - i);
}

TEST(BSplineField, BezierCellsReproduceTheFieldAndBoundIt) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const BSplineField f = random_field(rng, {5, 4, 3}, {10, 9, 8});
  const Index3 cells = f.num_cells();
  for (int trial = 0; trial < 30; ++trial) {
    const Index3 cell{static_cast<int>(u(rng) * cells[0]), static_cast<int>(u(rng) * cells[1]),
                      static_cast<int>(u(rng) * cells[2])};
    const BezierCell bc = f.bezier_cell(cell);
    for (int s = 0; s < 10; ++s) {
      const Vec3 local{u(rng), u(rng), u(rng)};
      Vec3 x;
      for (int a = 0; a < 3; ++a) x[a] = bc.box.lo[a] + local[a] * (bc.box.hi[a] - bc.box.lo[a]);
      double v = 0;
      const Index3 d = bc.degree;
      for (int k = 0; k <= d[2]; ++k)
        for (int j = 0; j <= d[1]; ++j)
          for (int i = 0; i <= d[0]; ++i)
            v += bc.coefficients[i + (d[0] + 1) * (j + (d[1] + 1) * k)] *
                 bernstein(d[0], i, local.x) * bernstein(d[1], j, local.y) *
                 bernstein(d[2], k, local.z);
      const double exact = f.value(x);
      EXPECT_NEAR(v, exact, 1e-12);
      EXPECT_LE(bc.min, exact + 1e-14);
      EXPECT_GE(bc.max, exact - 1e-14);
    }
  }
}

TEST(BSplineField, BezierRangeIsTheRangeOfTheBezierCell) {
  // bezier_range has its own fixed-size passes (read in place or gathered): they must give the
  // cell's coefficient range exactly, on every cell, for every degree and store.
  std::mt19937_64 rng(13);
  for (const Index3 degree : {Index3{3, 3, 3}, Index3{4, 4, 4}, Index3{5, 5, 5}, Index3{5, 4, 3}}) {
    const auto [f, g] = dense_and_gathered(rng, {random_knots(rng, degree[0], degree[0] + 5),
                                                 random_knots(rng, degree[1], degree[1] + 4),
                                                 random_knots(rng, degree[2], degree[2] + 6)});
    const Index3 n = f.num_cells();
    for (int z = 0; z < n[2]; ++z)
      for (int y = 0; y < n[1]; ++y)
        for (int x = 0; x < n[0]; ++x) {
          const BezierCell bc = f.bezier_cell({x, y, z});
          for (const BSplineField* h : {&f, &g}) {
            const auto [lo, hi] = h->bezier_range({x, y, z});
            EXPECT_EQ(lo, bc.min) << degree[0] << degree[1] << degree[2] << " " << x << y << z;
            EXPECT_EQ(hi, bc.max) << degree[0] << degree[1] << degree[2] << " " << x << y << z;
          }
        }
    EXPECT_THROW(f.bezier_range({n[0], 0, 0}), Error);
  }
}

TEST(BSplineField, EveryOrderAndStoreGivesTheSameJet) {
  // Evaluation reads dense coefficients in place, one code path per degree and highest order;
  // a jet of lower order must be the order-4 jet cut off, and a gathered store the same field.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Index3 degree : {Index3{3, 3, 3}, Index3{4, 4, 4}, Index3{5, 5, 5}, Index3{5, 4, 3}}) {
    const Index3 n{degree[0] + 7, degree[1] + 5, degree[2] + 6};
    const auto [f, g] = dense_and_gathered(rng, {KnotVector::uniform(degree[0], n[0], -1, 2),
                                                 KnotVector::uniform(degree[1], n[1], 0, 1),
                                                 KnotVector::uniform(degree[2], n[2], 5, 7)});
    const Box box = f.domain();
    for (int trial = 0; trial < 50; ++trial) {
      Vec3 x;
      for (int a = 0; a < 3; ++a) x[a] = box.lo[a] + 0.5 * (u(rng) + 1) * (box.hi[a] - box.lo[a]);
      const FieldJet full = f.evaluate(x, 4);
      const FieldJet gathered = g.evaluate(x, 4);
      for (int i = 0; i < kJetSize; ++i)
        EXPECT_NEAR(gathered.d[i], full.d[i], 1e-12 * (1 + std::abs(full.d[i])));
      for (int mo = 0; mo < 4; ++mo) {
        const FieldJet cut = f.evaluate(x, mo);
        const int kept = (mo + 1) * (mo + 2) * (mo + 3) / 6;  // partials of order <= mo
        for (int i = 0; i < kJetSize; ++i)
          EXPECT_NEAR(cut.d[i], i < kept ? full.d[i] : 0.0, 1e-12 * (1 + std::abs(full.d[i])))
              << "degree " << degree[0] << degree[1] << degree[2] << " order " << mo << " slot "
              << i;
      }
    }
  }
}

TEST(BSplineField, RejectsDegreesOutOfRangeAndMismatchedCoefficients) {
  std::mt19937_64 rng(6);
  auto coeffs = std::make_shared<DenseCoefficients>(Index3{6, 6, 6}, std::vector<double>(216, 0.0));
  EXPECT_THROW(BSplineField({KnotVector::uniform(2, 6, 0, 1), KnotVector::uniform(3, 6, 0, 1),
                             KnotVector::uniform(3, 6, 0, 1)},
                            coeffs),
               Error);
  EXPECT_THROW(BSplineField({KnotVector::uniform(3, 7, 0, 1), KnotVector::uniform(3, 6, 0, 1),
                             KnotVector::uniform(3, 6, 0, 1)},
                            coeffs),
               Error);
}

}  // namespace
}  // namespace ridges
