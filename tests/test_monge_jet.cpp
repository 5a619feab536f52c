// Differential geometry of isosurfaces against closed forms, finite differences along lines of
// curvature, and rotation invariance.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "ridges/error.hpp"
#include "ridges/extract/seed_refinement.hpp"
#include "ridges/surface/monge_jet.hpp"
#include "ridges/surface/surface_projection.hpp"
#include "support/geometry_support.hpp"

namespace ridges {
namespace {

using test::Ellipsoid;

const Box kEllipsoidBox{{-3.5, -2.5, -1.5}, {3.5, 2.5, 1.5}};
const Ellipsoid kEllipsoid{3, 2, 1};

Surface ellipsoid_surface() {
  return test::polynomial_surface(kEllipsoid.polynomial(), kEllipsoidBox);
}

TEST(MongeJet, SphereCurvatureIsOneOverRWithInteriorNormals) {
  const double R = 1.7;
  for (Interior side : {Interior::Below, Interior::Above}) {
    const Surface s =
        test::polynomial_surface("x^2+y^2+z^2-2.89", Box{{-2, -2, -2}, {2, 2, 2}}, 0.0, side);
    std::mt19937_64 rng(11);
    for (int i = 0; i < 50; ++i) {
      const Vec3 dir = test::random_unit(rng);
      const Vec3 p = project_to_surface(s, 1.1 * dir);
      EXPECT_NEAR(norm(p), R, 1e-12);
      const MongeJet m = monge_jet_at(s, p);
      const double expected = side == Interior::Below ? 1 / R : -1 / R;
      EXPECT_NEAR(m.k1, expected, 1e-12);
      EXPECT_NEAR(m.k2, expected, 1e-12);
      // The interior normal points to the centre when the interior is f < a.
      EXPECT_NEAR(dot(m.normal, dir), side == Interior::Below ? -1.0 : 1.0, 1e-12);
      EXPECT_NEAR(m.phi1, 0.0, 1e-10);
      EXPECT_NEAR(m.phi2, 0.0, 1e-10);
      // Right-handed orthonormal frame.
      EXPECT_NEAR(dot(cross(m.t1, m.t2), m.normal), 1.0, 1e-12);
    }
  }
}

TEST(MongeJet, SphereFourthOrderCoefficients) {
  // z = R - sqrt(R^2 - r^2) = r^2/(2R) + r^4/(8R^3): c0 = c4 = 3/R^3, c2 = 1/R^3, c1 = c3 = 0.
  const double R = 2.0;
  const Surface s = test::polynomial_surface("x^2+y^2+z^2-4", Box{{-3, -3, -3}, {3, 3, 3}});
  const MongeJet m = monge_jet_at(s, project_to_surface(s, {0.3, -1.2, 1.1}));
  EXPECT_NEAR(m.c[0], 3 / (R * R * R), 1e-11);
  EXPECT_NEAR(m.c[2], 1 / (R * R * R), 1e-11);
  EXPECT_NEAR(m.c[4], 3 / (R * R * R), 1e-11);
  EXPECT_NEAR(m.c[1], 0, 1e-11);
  EXPECT_NEAR(m.c[3], 0, 1e-11);
}

TEST(MongeJet, EllipsoidCurvaturesMatchClosedFormGaussianAndMean) {
  const Surface s = ellipsoid_surface();
  std::mt19937_64 rng(12);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p = kEllipsoid.radial_point(test::random_unit(rng));
    const MongeJet m = monge_jet_at(s, p);
    EXPECT_NEAR(m.k1 * m.k2, kEllipsoid.gaussian_curvature(p), 1e-11);
    EXPECT_NEAR(0.5 * (m.k1 + m.k2), kEllipsoid.mean_curvature(p), 1e-11);
    EXPECT_GE(m.k1, m.k2);
    EXPECT_GT(m.k2, 0);  // convex with interior normals
  }
}

TEST(MongeJet, RidgeFunctionsAreDerivativesOfCurvatureAlongPrincipalDirections) {
  const Surface s = ellipsoid_surface();
  std::mt19937_64 rng(13);
  int checked = 0;
  for (int i = 0; i < 60; ++i) {
    const Vec3 p = kEllipsoid.radial_point(test::random_unit(rng));
    const MongeJet m = monge_jet_at(s, p);
    if (m.k1 - m.k2 < 0.05) continue;  // principal directions are ill-conditioned near umbilics
    const double h = 2e-3;
    for (int which : {1, 2}) {
      const int other = 3 - which;
      // Curvature k_which at arc length s along the line of curvature `line` through p.
      auto along = [&](int line, double arc) {
        if (arc == 0) return which == 1 ? m.k1 : m.k2;
        const Vec3 t = line == 1 ? m.t1 : m.t2;
        return test::curvature(
            s, test::walk_line_of_curvature(s, p, line, arc > 0 ? t : -t, std::abs(arc), 8), which);
      };
      // Fourth-order central differences.
      auto first = [&](int line) {
        return (8 * (along(line, h) - along(line, -h)) -
                (along(line, 2 * h) - along(line, -2 * h))) /
               (12 * h);
      };
      const double second = (-along(which, 2 * h) + 16 * along(which, h) - 30 * along(which, 0) +
                             16 * along(which, -h) - along(which, -2 * h)) /
                            (12 * h * h);
      const double d_own = first(which), d_other = first(other);
      EXPECT_NEAR(which == 1 ? m.phi1 : m.phi2, d_own, 1e-7 * (1 + std::abs(d_own)));
      // P_i / (k_i - k_j) is the second derivative of k_i along its line of curvature.
      const double predicted = which == 1 ? m.P1 / (m.k1 - m.k2) : m.P2 / (m.k2 - m.k1);
      EXPECT_NEAR(predicted, second, 1e-5 * (1 + std::abs(second)));
      // b1 = derivative of k1 along t2, b2 = derivative of k2 along t1 (DESIGN.md section 3).
      EXPECT_NEAR(which == 1 ? m.b[1] : m.b[2], d_other, 1e-7 * (1 + std::abs(d_other)));
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
}

TEST(MongeJet, PrincipalEllipsesAreRidgesOfTheDocumentedTypes) {
  const Surface s = ellipsoid_surface();
  const double a = kEllipsoid.a, b = kEllipsoid.b, c = kEllipsoid.c;
  // Umbilics lie on the y = 0 ellipse at x = +-a sqrt((a^2-b^2)/(a^2-c^2)).
  const double umbilic_angle = std::acos(std::sqrt((a * a - b * b) / (a * a - c * c)));
  for (int i = 0; i < 72; ++i) {
    const double th = (i + 0.5) * 2 * M_PI / 72;
    {  // z = 0: max crest.
      const MongeJet m = monge_jet_at(s, {a * std::cos(th), b * std::sin(th), 0});
      EXPECT_NEAR(m.phi1, 0, 1e-10);
      EXPECT_LT(m.P1, 0);
      EXPECT_GT(std::abs(m.k1), std::abs(m.k2));
    }
    {  // x = 0: min ridge, elliptic, not a crest.
      const MongeJet m = monge_jet_at(s, {0, b * std::cos(th), c * std::sin(th)});
      EXPECT_NEAR(m.phi2, 0, 1e-10);
      EXPECT_LT(m.P2, 0);
      EXPECT_LT(std::abs(m.k2), std::abs(m.k1));
    }
    {  // y = 0: min ridge through (+-a, 0, 0), max ridge through (0, 0, +-c), both hyperbolic.
      const double ct = std::abs(std::cos(th));
      const double angle_from_x = std::acos(std::min(1.0, ct));
      if (std::abs(angle_from_x - umbilic_angle) < 0.05) continue;
      const MongeJet m = monge_jet_at(s, {a * std::cos(th), 0, c * std::sin(th)});
      if (angle_from_x < umbilic_angle) {
        EXPECT_NEAR(m.phi2, 0, 1e-10) << th;
        EXPECT_GT(m.P2, 0) << th;
      } else {
        EXPECT_NEAR(m.phi1, 0, 1e-10) << th;
        EXPECT_GT(m.P1, 0) << th;
      }
    }
  }
}

TEST(MongeJet, RotatedEllipsoidHasTheSameInvariantsAtCorrespondingPoints) {
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 3; ++trial) {
    const test::Rotation R = test::random_rotation(rng);
    const std::string text = test::rotated_ellipsoid_text(kEllipsoid, R);
    const Surface rotated =
        test::polynomial_surface(text, Box{{-3.2, -3.2, -3.2}, {3.2, 3.2, 3.2}});
    const Surface body = ellipsoid_surface();
    for (int i = 0; i < 40; ++i) {
      const Vec3 p = kEllipsoid.radial_point(test::random_unit(rng));
      const MongeJet m = monge_jet_at(body, p);
      const Vec3 q = project_to_surface(rotated, R.apply(p));
      EXPECT_LT(norm(q - R.apply(p)), 1e-12);
      const MongeJet mr = monge_jet_at(rotated, q);
      EXPECT_NEAR(mr.k1, m.k1, 1e-9);
      EXPECT_NEAR(mr.k2, m.k2, 1e-9);
      EXPECT_LT(norm(mr.normal - R.apply(m.normal)), 1e-9);
      if (m.k1 - m.k2 < 1e-3) continue;
      // Directions agree up to sign; odd coefficients flip with them.
      const double s1 = dot(mr.t1, R.apply(m.t1)) > 0 ? 1 : -1;
      const double s2 = dot(mr.t2, R.apply(m.t2)) > 0 ? 1 : -1;
      EXPECT_LT(norm(mr.t1 - s1 * R.apply(m.t1)), 1e-8);
      EXPECT_LT(norm(mr.t2 - s2 * R.apply(m.t2)), 1e-8);
      EXPECT_NEAR(mr.phi1, s1 * m.phi1, 1e-9);
      EXPECT_NEAR(mr.phi2, s2 * m.phi2, 1e-9);
      EXPECT_NEAR(mr.b[1], s2 * m.b[1], 1e-9);
      EXPECT_NEAR(mr.b[2], s1 * m.b[2], 1e-9);
      EXPECT_NEAR(mr.P1, m.P1, 1e-9 * (1 + std::abs(m.P1)));
      EXPECT_NEAR(mr.P2, m.P2, 1e-9 * (1 + std::abs(m.P2)));
      for (int k = 0; k < 5; k += 2) EXPECT_NEAR(mr.c[k], m.c[k], 1e-8 * (1 + std::abs(m.c[k])));
    }
  }
}

// The Hessian of k_i (seed_refinement.hpp, Newton's Jacobian for critical points) against
// central differences of grad_S k_i between surface points on either side, on the tangle, whose
// fourth-order coefficients are far from those of a quadric.
TEST(MongeJet, CurvatureHessianIsTheDerivativeOfTheCurvatureGradient) {
  const Surface s =
      test::polynomial_surface("x^4-5*x^2+y^4-5*y^2+z^4-5*z^2+11.8", Box{{-3, -3, -3}, {3, 3, 3}});
  std::mt19937_64 rng(17);
  int checked = 0;
  for (int i = 0; i < 80; ++i) {
    const Vec3 p = project_to_surface(s, 2.2 * test::random_unit(rng));
    const MongeJet m = monge_jet_at(s, p);
    if (m.k1 - m.k2 < 0.1 * (std::abs(m.k1) + std::abs(m.k2))) continue;  // near an umbilic
    const double h = 1e-4;
    for (Curvature c : {Curvature::Max, Curvature::Min}) {
      const CurvatureHessian H = curvature_hessian(m, c);
      const Vec3 e[2] = {m.t1, m.t2};
      double fd[2][2];
      for (int col = 0; col < 2; ++col) {
        const Vec3 plus =
            curvature_gradient(monge_jet_at(s, project_to_surface(s, p + h * e[col])), c);
        const Vec3 minus =
            curvature_gradient(monge_jet_at(s, project_to_surface(s, p - h * e[col])), c);
        for (int row = 0; row < 2; ++row) fd[row][col] = dot(plus - minus, e[row]) / (2 * h);
      }
      const double scale = 1 + std::abs(H.xx) + std::abs(H.xy) + std::abs(H.yy);
      EXPECT_NEAR(H.xx, fd[0][0], 1e-5 * scale);
      EXPECT_NEAR(H.xy, fd[0][1], 1e-5 * scale);
      EXPECT_NEAR(H.xy, fd[1][0], 1e-5 * scale);
      EXPECT_NEAR(H.yy, fd[1][1], 1e-5 * scale);
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
}

TEST(MongeJet, ZeroGradientIsReportedNotComputed) {
  const Surface s = test::polynomial_surface("x^2+y^2+z^2", Box{{-1, -1, -1}, {1, 1, 1}});
  MongeJet m;
  EXPECT_FALSE(compute_monge_jet(s.field->evaluate({0, 0, 0}), Interior::Below, m));
  EXPECT_THROW(monge_jet_at(s, {0, 0, 0}), Error);
}

TEST(Projection, FailsCleanlyWhereThereIsNoSurface) {
  const Surface s = test::polynomial_surface("x^2+y^2+z^2-1", Box{{-2, -2, -2}, {2, 2, 2}});
  EXPECT_NEAR(norm(project_to_surface(s, {2.5, 0.1, 0})), 1.0,
              1e-12);                                     // clamped into the box first
  EXPECT_THROW(project_to_surface(s, {0, 0, 0}), Error);  // gradient vanishes
  const Surface none = test::polynomial_surface("x^2+y^2+z^2+1", Box{{-2, -2, -2}, {2, 2, 2}});
  EXPECT_THROW(project_to_surface(none, {1, 0.5, 0.2}), Error);
  EXPECT_THROW(project_to_surface(s, {std::nan(""), 0, 0}), Error);
}

}  // namespace
}  // namespace ridges
