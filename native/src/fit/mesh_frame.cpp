#include "ridges/fit/mesh_frame.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "ridges/error.hpp"

namespace ridges {

namespace {

using Matrix = Eigen::Matrix3d;

// The area-weighted mean of n (x) n (x) n (x) n over the surface's unit normals.
struct FourthMoment {
  double m[3][3][3][3] = {};

  double of(const Eigen::Vector3d& v) const { return v.dot(thrice(v)); }
  // M(v, v, v, .): a quarter of the gradient of of(v).
  Eigen::Vector3d thrice(const Eigen::Vector3d& v) const {
    Eigen::Vector3d out = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < 3; ++l) out[l] += m[i][j][k][l] * v[i] * v[j] * v[k];
    return out;
  }
  // How well the columns of Q line up with the normals (the objective).
  double alignment(const Matrix& Q) const { return of(Q.col(0)) + of(Q.col(1)) + of(Q.col(2)); }
  // Its gradient over turns Q exp([w]x) at w = 0: 4 sum_c e_c x (Q^T M(q_c, q_c, q_c, .)).
  Eigen::Vector3d gradient(const Matrix& Q) const {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int c = 0; c < 3; ++c)
      g += 4 * Eigen::Vector3d::Unit(c).cross(Q.transpose() * thrice(Q.col(c)));
    return g;
  }
};

Matrix turn(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle == 0) return Matrix::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// Newton's method on Q exp([w]x): the exact gradient, its Jacobian by central differences
// (they change the step, not where it ends). A few steps from a start within a basin.
Matrix refine(const FourthMoment& M, Matrix Q) {
  constexpr double h = 1e-4;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const Eigen::Vector3d g = M.gradient(Q);
    Matrix H;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(i);
      H.col(i) = (M.gradient(Q * turn(d)) - M.gradient(Q * turn(-d))) / (2 * h);
    }
    H = 0.5 * (H + H.transpose()).eval();
    Eigen::Vector3d step = -H.ldlt().solve(g);
    // Away from a maximum (H not negative definite, or a step that loses): go up the gradient.
    if (!step.allFinite() || step.norm() > 0.2 || M.alignment(Q * turn(step)) < M.alignment(Q))
      step = 0.05 * g;
    Q = Q * turn(step);
    if (step.norm() < 1e-13) break;
  }
  return Q;
}

// Rotations spread evenly over SO(3) (Alexa 2022, "Super-Fibonacci spirals"): a fixed,
// deterministic set of starts.
std::vector<Matrix> even_rotations(int n) {
  constexpr double phi = std::numbers::sqrt2, psi = 1.533751168755204288118041;
  std::vector<Matrix> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double s = i + 0.5, r = std::sqrt(s / n), R = std::sqrt(1 - s / n);
    const double alpha = 2 * std::numbers::pi * s / phi, beta = 2 * std::numbers::pi * s / psi;
    const Eigen::Quaterniond q(R * std::cos(beta), r * std::sin(alpha), r * std::cos(alpha),
                               R * std::sin(beta));
    out.push_back(q.normalized().toRotationMatrix());
  }
  return out;
}

}  // namespace

MeshFrame surface_frame(const std::vector<FitSample>& samples) {
  FourthMoment M;
  Vec3 centroid{0, 0, 0};
  double area = 0;
  for (const FitSample& s : samples) {
    const double length = norm(s.normal);
    if (!(s.weight > 0) || !(length > 0)) continue;
    area += s.weight;
    centroid = centroid + s.weight * s.position;
    const double u[3] = {s.normal.x / length, s.normal.y / length, s.normal.z / length};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < 3; ++l) M.m[i][j][k][l] += s.weight * u[i] * u[j] * u[k] * u[l];
  }
  if (!(area > 0)) throw Error("surface frame: no sample has a weight and a normal");
  for (auto& a : M.m)
    for (auto& b : a)
      for (auto& c : b)
        for (double& d : c) d /= area;

  // The best of a few thousand even starts, each of the best few refined to its maximum (on the
  // shared meshes and their rotations the same maximum to 1e-6 degrees).
  std::vector<std::pair<double, Matrix>> starts;
  for (const Matrix& Q : even_rotations(4096)) starts.emplace_back(M.alignment(Q), Q);
  constexpr std::size_t kRefined = 48;
  std::partial_sort(starts.begin(), starts.begin() + kRefined, starts.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  double best = -1;
  Matrix Q = Matrix::Identity();
  for (std::size_t i = 0; i < kRefined; ++i) {
    const Matrix R = refine(M, starts[i].second);
    const double e = M.alignment(R);
    if (e > best) best = e, Q = R;
  }
  // Of the 24 equivalent axes, one the mesh itself picks, so that a turned mesh gets its frame
  // in the same order and with the same signs (the field's sums then run in the same order, and
  // differ only by the vertices' rounding): the axes by decreasing second moment of the surface,
  // each pointing where its third moment is positive, the least skewed one flipped if that
  // makes a reflection.
  const Eigen::Vector3d c{centroid.x / area, centroid.y / area, centroid.z / area};
  Eigen::Vector3d m2 = Eigen::Vector3d::Zero(), m3 = Eigen::Vector3d::Zero();
  for (const FitSample& s : samples) {
    if (!(s.weight > 0) || !(norm(s.normal) > 0)) continue;
    const Eigen::Vector3d x =
        Q.transpose() * (Eigen::Vector3d{s.position.x, s.position.y, s.position.z} - c);
    m2 += s.weight * x.cwiseProduct(x);
    m3 += s.weight * x.cwiseProduct(x).cwiseProduct(x);
  }
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int i, int j) { return m2[i] > m2[j]; });
  Matrix chosen;
  Eigen::Vector3d skew;
  for (int k = 0; k < 3; ++k) {
    const int i = order[k];
    const double sign = m3[i] < 0 ? -1 : 1;
    chosen.col(k) = sign * Q.col(i);
    skew[k] = std::abs(m3[i]) / std::pow(std::max(m2[i], 1e-300), 1.5);
  }
  if (chosen.determinant() < 0) {
    int least = 0;
    for (int k = 1; k < 3; ++k)
      if (skew[k] < skew[least]) least = k;
    chosen.col(least) = -chosen.col(least);
  }

  MeshFrame out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out.world_from_frame.R[i][j] = chosen(i, j);
  out.world_from_frame.t = {c.x(), c.y(), c.z()};
  out.alignment = best;
  return out;
}

MeshFrame mesh_frame(const std::vector<Vec3>& vertices,
                     const std::vector<std::array<std::int32_t, 3>>& triangles) {
  // Each triangle as a sample at its centroid, with its normal and area.
  std::vector<FitSample> samples;
  samples.reserve(triangles.size());
  for (const auto& t : triangles) {
    const Vec3 a = vertices[t[0]], b = vertices[t[1]], c = vertices[t[2]];
    const Vec3 n = cross(b - a, c - a);
    samples.push_back({(1.0 / 3) * (a + b + c), n, 0.5 * norm(n)});
  }
  return surface_frame(samples);
}

}  // namespace ridges
