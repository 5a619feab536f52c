// How isolated an umbilic is (umbilic_isolation, from the Monge cubic), against a finite-difference
// Jacobian of the traceless curvature around it, on the exact ellipsoid, and on a surface of
// revolution whose umbilics form a circle (isolation near 0). And what the confidence makes of it.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "ridges/extract/confidence.hpp"
#include "ridges/extract/umbilic_geometry.hpp"
#include "ridges/surface/monge_jet.hpp"
#include "ridges/surface/surface_projection.hpp"
#include "support/geometry_support.hpp"

namespace ridges {
namespace {

// (k1 - k2)(cos 2 psi, sin 2 psi) at the surface point nearest p, psi the angle of t1 in (e1, e2):
// the traceless second fundamental form in a fixed frame (a line field: psi and psi + pi alike).
std::array<double, 2> traceless(const Surface& s, Vec3 p, Vec3 e1, Vec3 e2) {
  const Vec3 q = project_to_surface(s, p);
  MongeJet m;
  EXPECT_TRUE(compute_monge_jet(s.field->evaluate(q, 2), s.interior, m));
  const double psi = std::atan2(dot(m.t1, e2), dot(m.t1, e1));
  return {(m.k1 - m.k2) * std::cos(2 * psi), (m.k1 - m.k2) * std::sin(2 * psi)};
}

// s_min / s_max of the central-difference Jacobian of `traceless` at the umbilic u.
double isolation_by_differences(const Surface& s, Vec3 u, double h) {
  MongeJet m;
  EXPECT_TRUE(compute_monge_jet(s.field->evaluate(u, 2), s.interior, m));
  const Vec3 e1 = m.t1, e2 = m.t2;
  double j[2][2];
  for (int c = 0; c < 2; ++c) {
    const Vec3 e = c == 0 ? e1 : e2;
    const auto plus = traceless(s, u + h * e, e1, e2), minus = traceless(s, u - h * e, e1, e2);
    for (int r = 0; r < 2; ++r) j[r][c] = (plus[r] - minus[r]) / (2 * h);
  }
  const double det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
  const double sum = j[0][0] * j[0][0] + j[0][1] * j[0][1] + j[1][0] * j[1][0] + j[1][1] * j[1][1];
  const double smax2 = 0.5 * (sum + std::sqrt(std::max(0.0, sum * sum - 4 * det * det)));
  return std::abs(det) / smax2;
}

TEST(UmbilicIsolation, ConformalAndLineCubics) {
  // C = Re (x + i y)^3 = x^3 - 3 x y^2 (a monkey saddle's, the 3-fold corner of a rounded cube):
  // k1 - k2 grows alike in every direction.
  EXPECT_NEAR(umbilic_isolation({1, 0, -1, 0}), 1.0, 1e-12);
  // C = x^3: the traceless form is (x / 2, 0), constant along y: a line of umbilics.
  EXPECT_NEAR(umbilic_isolation({1, 0, 0, 0}), 0.0, 1e-12);
  EXPECT_EQ(umbilic_isolation({0, 0, 0, 0}), 0.0);
  // Invariant under turning the frame by 90 degrees (x -> y, y -> -x: b0 b1 b2 b3 -> b3 -b2 b1
  // -b0).
  EXPECT_NEAR(umbilic_isolation({0.3, -0.7, 0.2, 1.1}), umbilic_isolation({1.1, -0.2, -0.7, -0.3}),
              1e-12);
}

// The exact ellipsoid x^2/9 + y^2/4 + z^2 = 1: its four umbilics are generic lemons.
TEST(UmbilicIsolation, EllipsoidUmbilicMatchesFiniteDifferences) {
  const Surface s =
      test::polynomial_surface("x^2/9+y^2/4+z^2-1", Box{{-3.3, -2.2, -1.1}, {3.3, 2.2, 1.1}});
  const Vec3 u{3 * std::sqrt(5.0 / 8), 0, std::sqrt(3.0 / 8)};
  const Umbilic found = classify_umbilic(s, u, 0.01);
  EXPECT_EQ(found.index, 0.5);
  const double fd = isolation_by_differences(s, u, 1e-3);
  std::printf("ellipsoid umbilic: isolation %.4f from the cubic, %.4f by differences\n",
              found.isolation, fd);
  EXPECT_NEAR(found.isolation, fd, 0.01);
  EXPECT_GT(found.isolation, 0.5);

  // Made lopsided by cubic terms, its umbilic moves and is no longer conformal.
  const Surface bent = test::polynomial_surface("x^2/9+y^2/4+z^2-1+0.04*x*y*z+0.03*y^3+0.02*x*z^2",
                                                Box{{-3.3, -2.4, -1.3}, {3.3, 2.4, 1.3}});
  const std::optional<Vec3> moved = locate_umbilic(bent, u, 0.5, 1e-10);
  ASSERT_TRUE(moved);
  const Umbilic lopsided = classify_umbilic(bent, *moved, 0.01);
  const double fd_bent = isolation_by_differences(bent, *moved, 1e-3);
  std::printf("lopsided umbilic: isolation %.4f from the cubic, %.4f by differences\n",
              lopsided.isolation, fd_bent);
  EXPECT_NEAR(lopsided.isolation, fd_bent, 0.01);
  EXPECT_LT(lopsided.isolation, 0.95);
}

// (x^2 + y^2)^2 + z^4 = 1, a surface of revolution: its meridian (rho^4 + z^4 = 1) is flat where it
// meets the equator and bent at 45 degrees, so between them its curvature passes the parallel's,
// on a whole circle of umbilics. There k1 - k2 does not grow along the circle.
TEST(UmbilicIsolation, CircleOfUmbilicsOnASurfaceOfRevolution) {
  const Surface s =
      test::polynomial_surface("(x^2+y^2)^2+z^4-1", Box{{-1.2, -1.2, -1.2}, {1.2, 1.2, 1.2}});
  // The meridian in y = 0: where the two curvatures cross, by bisection on the signed difference
  // (meridian's minus the parallel's; the parallel's direction there is y).
  const auto crossing = [&](double angle) {
    const Vec3 q = project_to_surface(s, {std::cos(angle), 0, std::sin(angle)});
    MongeJet m;
    EXPECT_TRUE(compute_monge_jet(s.field->evaluate(q, 2), s.interior, m));
    const bool t1_parallel = std::abs(m.t1.y) > std::abs(m.t2.y);
    return std::pair{q, t1_parallel ? m.k2 - m.k1 : m.k1 - m.k2};
  };
  double lo = 0.02, hi = 0.75;  // equator side: the parallel's larger; 43 degrees: the meridian's
  ASSERT_LT(crossing(lo).second, 0);
  ASSERT_GT(crossing(hi).second, 0);
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (crossing(mid).second < 0 ? lo : hi) = mid;
  }
  const Vec3 u = crossing(0.5 * (lo + hi)).first;
  const Umbilic found = classify_umbilic(s, u, 0.01);
  const double fd = isolation_by_differences(s, u, 1e-3);
  std::printf(
      "circle of umbilics at z = %.4f: isolation %.2e from the cubic, %.2e by differences\n", u.z,
      found.isolation, fd);
  EXPECT_LT(found.isolation, 1e-3);
  EXPECT_LT(fd, 1e-2);

  // With noise, such an umbilic is not shown however large its cubic; a generic one is.
  ConfidenceModel model;
  model.noise = 1e-3;
  model.feature_scale = 0.5;
  const double sigma = model.third_derivative_noise();
  std::vector<Umbilic> umbilics(2);
  for (Umbilic& v : umbilics) v.cubic = 10 * sigma;
  umbilics[0].isolation = 0.97;  // the meshed ellipsoid's (its fit's)
  umbilics[1].isolation = found.isolation;
  assess_umbilics(umbilics, model);
  EXPECT_GT(umbilics[0].confidence, 0.99);
  EXPECT_LT(umbilics[1].confidence, 0.01);
}

}  // namespace
}  // namespace ridges
