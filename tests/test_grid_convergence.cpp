// A grid sampled from a smooth function: the B-spline isosurface's curvatures converge to the
// function's as the spacing shrinks. The reference uses Goldman's closed forms for implicit
// surfaces (K and H from the gradient and Hessian), not the Monge code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "ridges/field/dense_grid.hpp"
#include "ridges/surface/monge_jet.hpp"
#include "ridges/surface/surface_projection.hpp"
#include "support/geometry_support.hpp"

namespace ridges {
namespace {

// f = x^2/a^2 + y^2/b^2 + z^2/c^2 - 1 + eps sin(w . x): a bumpy ellipsoid.
struct Bumpy {
  double a = 2.5, b = 2.0, c = 1.5, eps = 0.08;
  Vec3 w{1.3, 0.9, 1.7};

  double value(Vec3 p) const {
    return p.x * p.x / (a * a) + p.y * p.y / (b * b) + p.z * p.z / (c * c) - 1 +
           eps * std::sin(dot(w, p));
  }
  Vec3 gradient(Vec3 p) const {
    const double k = eps * std::cos(dot(w, p));
    return Vec3{2 * p.x / (a * a), 2 * p.y / (b * b), 2 * p.z / (c * c)} + k * w;
  }
  void hessian(Vec3 p, double H[3][3]) const {
    const double s = -eps * std::sin(dot(w, p));
    const double d[3] = {2 / (a * a), 2 / (b * b), 2 / (c * c)};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) H[i][j] = (i == j ? d[i] : 0.0) + s * w[i] * w[j];
  }
  Vec3 project(Vec3 p) const {
    for (int i = 0; i < 100; ++i) {
      const Vec3 g = gradient(p);
      p = p - (value(p) / dot(g, g)) * g;
    }
    return p;
  }
  // Principal curvatures with interior f < 0 (convex positive), from Goldman (2005):
  // K = -det([H g; g^T 0]) / |g|^4, mean = (|g|^2 tr H - g^T H g) / (2 |g|^3).
  void curvatures(Vec3 p, double& k1, double& k2) const {
    double H[3][3];
    hessian(p, H);
    const Vec3 g = gradient(p);
    double adj[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
        adj[j][i] = H[i1][j1] * H[i2][j2] - H[i1][j2] * H[i2][j1];
      }
    double gadjg = 0, gHg = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        gadjg += g[i] * adj[i][j] * g[j];
        gHg += g[i] * H[i][j] * g[j];
      }
    const double gg = dot(g, g);
    const double K = gadjg / (gg * gg);
    const double mean = (gg * (H[0][0] + H[1][1] + H[2][2]) - gHg) / (2 * gg * std::sqrt(gg));
    const double r = std::sqrt(std::max(0.0, mean * mean - K));
    k1 = mean + r;
    k2 = mean - r;
  }
};

double max_curvature_error(const Bumpy& f, double h, const std::vector<Vec3>& points) {
  const double half = 6.0;
  const int n = static_cast<int>(std::lround(2 * half / h)) + 1;
  DenseGrid grid{{n, n, n}, {h, h, h}, {-half, -half, -half}, {}};
  grid.values.resize(static_cast<std::size_t>(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        grid.values[i + n * (j + static_cast<std::size_t>(n) * k)] =
            f.value(grid.origin + Vec3{i * h, j * h, k * h});
  const Surface s{std::make_shared<BSplineField>(make_grid_field(grid, 5)), 0.0, Interior::Below};
  double worst = 0;
  for (const Vec3& p : points) {
    double k1, k2;
    f.curvatures(p, k1, k2);
    const MongeJet m = monge_jet_at(s, project_to_surface(s, p));
    worst = std::max({worst, std::abs(m.k1 - k1), std::abs(m.k2 - k2)});
  }
  return worst;
}

TEST(GridConvergence, CurvaturesConvergeAtSecondOrderInTheSpacing) {
  const Bumpy f;
  std::mt19937_64 rng(21);
  std::vector<Vec3> points;
  for (int i = 0; i < 25; ++i) points.push_back(f.project(2.0 * test::random_unit(rng)));
  const double spacings[] = {0.4, 0.2, 0.1};
  double errors[3];
  for (int i = 0; i < 3; ++i) errors[i] = max_curvature_error(f, spacings[i], points);
  for (int i = 0; i < 3; ++i)
    std::printf("spacing %.2f: max |dk| = %.3e\n", spacings[i], errors[i]);
  for (int i = 0; i + 1 < 3; ++i) {
    const double order = std::log2(errors[i] / errors[i + 1]);
    std::printf("observed order %.2f\n", order);
    EXPECT_GT(order, 1.7);
    EXPECT_LT(order, 2.5);
  }
  EXPECT_LT(errors[2], 0.02);
}

}  // namespace
}  // namespace ridges
