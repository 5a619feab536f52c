// The tracer's predictor against a curve known in closed form: a circle of latitude on a sphere,
// which bends both toward the sphere's centre (normal curvature 1/R) and within the sphere
// (geodesic curvature cot(theta) / R).
#include <gtest/gtest.h>

#include <cmath>

#include "ridges/extract/ridge_tracer.hpp"
#include "ridges/surface/monge_jet.hpp"
#include "support/geometry_support.hpp"

namespace ridges {
namespace {

struct Latitude {
  double R = 2, theta = 1.0;
  double rho() const { return R * std::sin(theta); }
  // The point and unit tangent at arc length s from (rho, 0, z).
  Vec3 point(double s) const {
    const double phi = s / rho();
    return {rho() * std::cos(phi), rho() * std::sin(phi), R * std::cos(theta)};
  }
  Vec3 tangent(double s) const {
    const double phi = s / rho();
    return {-std::sin(phi), std::cos(phi), 0};
  }
};

TEST(RidgeTracer, PredictorIsSecondOrderOnALatitudeCircle) {
  const Latitude c;
  const Surface s = test::polynomial_surface("x^2+y^2+z^2-4", Box{{-3, -3, -3}, {3, 3, 3}});
  const Vec3 p0 = c.point(0), T = c.tangent(0);
  const MongeJet m = monge_jet_at(s, p0);
  ASSERT_NEAR(m.k1, 1 / c.R, 1e-12);

  // The turning measured from two tangents, about the inward normal: -cot(theta) / R for this
  // direction of travel (the circle's centre lies on the far side of n x T).
  const double exact = -1 / (std::tan(c.theta) * c.R);
  const double d = 1e-3;
  EXPECT_NEAR(geodesic_turning(T, c.tangent(d), m.normal, d), exact, 1e-3 * std::abs(exact));

  // Halving the step cuts the error about 8 times with both terms (third order), about 4 times
  // with either left out (the first-order guess p + h T, or no geodesic term).
  auto error = [&](double h, double geodesic, bool bend) {
    const Vec3 guess = bend ? predict_on_surface(m, p0, T, geodesic, h) : p0 + h * T;
    return norm(guess - c.point(h));
  };
  for (double h : {0.2, 0.1}) {
    const double full = error(h, exact, true) / error(0.5 * h, exact, true);
    const double flat = error(h, 0, true) / error(0.5 * h, 0, true);
    const double first = error(h, 0, false) / error(0.5 * h, 0, false);
    EXPECT_GT(full, 7) << h;
    EXPECT_LT(full, 9) << h;
    EXPECT_NEAR(flat, 4, 0.5) << h;
    EXPECT_NEAR(first, 4, 0.5) << h;
    EXPECT_LT(error(h, exact, true), 0.05 * error(h, 0, false)) << h;
  }
}

}  // namespace
}  // namespace ridges
