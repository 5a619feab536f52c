// Independent references for the geometry tests: closed forms and walks along lines of curvature.
#pragma once

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "ridges/field/polynomial_field.hpp"
#include "ridges/surface/monge_jet.hpp"
#include "ridges/surface/surface.hpp"

namespace ridges::test {

// Surface of a polynomial given as text on a box.
inline Surface polynomial_surface(const std::string& text, Box box, double iso = 0.0,
                                  Interior interior = Interior::Below) {
  return Surface{std::make_shared<BSplineField>(make_polynomial_field(parse_polynomial(text), box)),
                 iso, interior};
}

// n points evenly spread over the unit sphere (a Fibonacci lattice), or over its upper half.
inline std::vector<Vec3> fibonacci_sphere(int n, bool upper_half = false) {
  std::vector<Vec3> points(n);
  for (int i = 0; i < n; ++i) {
    const double z = upper_half ? 1 - (i + 0.5) / n : 1 - (2 * i + 1.0) / n;
    const double rho = std::sqrt(1 - z * z), a = i * std::numbers::pi * (3 - std::sqrt(5.0));
    points[i] = {rho * std::cos(a), rho * std::sin(a), z};
  }
  return points;
}

inline Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  for (;;) {
    Vec3 v{n(rng), n(rng), n(rng)};
    if (norm(v) > 1e-3) return normalized(v);
  }
}

// A rotation matrix, and a random one from a uniformly random unit quaternion.
struct Rotation {
  double r[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  Vec3 apply(Vec3 v) const {
    return {r[0][0] * v.x + r[0][1] * v.y + r[0][2] * v.z,
            r[1][0] * v.x + r[1][1] * v.y + r[1][2] * v.z,
            r[2][0] * v.x + r[2][1] * v.y + r[2][2] * v.z};
  }
  Vec3 apply_inverse(Vec3 v) const {
    return {r[0][0] * v.x + r[1][0] * v.y + r[2][0] * v.z,
            r[0][1] * v.x + r[1][1] * v.y + r[2][1] * v.z,
            r[0][2] * v.x + r[1][2] * v.y + r[2][2] * v.z};
  }
};

inline Rotation random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  double q[4] = {n(rng), n(rng), n(rng), n(rng)};
  const double l = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& v : q) v /= l;
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
           {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
           {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
}

// Ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 with interior normals (convex positive).
struct Ellipsoid {
  double a, b, c;

  std::string polynomial() const {
    return "x^2/" + std::to_string(a * a) + "+y^2/" + std::to_string(b * b) + "+z^2/" +
           std::to_string(c * c) + "-1";
  }
  // The point of the surface on the ray from the centre along d.
  Vec3 radial_point(Vec3 d) const {
    const double s = std::sqrt(d.x * d.x / (a * a) + d.y * d.y / (b * b) + d.z * d.z / (c * c));
    return (1.0 / s) * d;
  }
  double gaussian_curvature(Vec3 p) const {
    const double h2 =
        p.x * p.x / std::pow(a, 4) + p.y * p.y / std::pow(b, 4) + p.z * p.z / std::pow(c, 4);
    return 1.0 / (a * a * b * b * c * c * h2 * h2);
  }
  double mean_curvature(Vec3 p) const {
    const double h2 =
        p.x * p.x / std::pow(a, 4) + p.y * p.y / std::pow(b, 4) + p.z * p.z / std::pow(c, 4);
    return (a * a + b * b + c * c - dot(p, p)) / (2 * a * a * b * b * c * c * std::pow(h2, 1.5));
  }
};

// The ellipsoid turned by R, as polynomial text f(R^T x): body coordinate u_i = sum_j R_ji x_j.
inline std::string rotated_ellipsoid_text(const Ellipsoid& e, const Rotation& R) {
  std::string text;
  const double axes[3] = {e.a, e.b, e.c};
  for (int i = 0; i < 3; ++i) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "+((%.17g*x%+.17g*y%+.17g*z)/%.17g)^2", R.r[0][i], R.r[1][i],
                  R.r[2][i], axes[i]);
    text += buf;
  }
  return text + "-1";
}

// Principal direction `which` (1 or 2) of the level set through x, oriented along `along`.
inline Vec3 principal_direction(const Surface& s, Vec3 x, int which, Vec3 along) {
  const MongeJet m = monge_jet_at(s, x);
  Vec3 t = which == 1 ? m.t1 : m.t2;
  return dot(t, along) < 0 ? -t : t;
}

// Walks arc length `distance` along the line of curvature `which` from p, starting along `dir`.
// The principal direction field is tangent to every level set, so classical RK4 on it follows
// the line of curvature to fourth order, with unit speed, staying on the surface.
inline Vec3 walk_line_of_curvature(const Surface& s, Vec3 p, int which, Vec3 dir, double distance,
                                   int steps = 16) {
  const double h = distance / steps;
  Vec3 x = p, heading = dir;
  for (int i = 0; i < steps; ++i) {
    const Vec3 k1 = principal_direction(s, x, which, heading);
    const Vec3 k2 = principal_direction(s, x + 0.5 * h * k1, which, k1);
    const Vec3 k3 = principal_direction(s, x + 0.5 * h * k2, which, k2);
    const Vec3 k4 = principal_direction(s, x + h * k3, which, k3);
    x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    heading = k4;
  }
  return x;
}

inline double curvature(const Surface& s, Vec3 x, int which) {
  const MongeJet m = monge_jet_at(s, x);
  return which == 1 ? m.k1 : m.k2;
}

}  // namespace ridges::test
