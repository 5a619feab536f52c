#include "ridges/fit/point_samples.hpp"

#include <tbb/parallel_for.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "ridges/point_grid.hpp"

namespace ridges {

namespace {

// Fewer neighbours than this give no sample: a plane and a quadric need some redundancy.
constexpr int kMinNeighbours = 10;
constexpr int kPatchSamples = 6;

}  // namespace

PointSamples sample_points(const std::vector<Vec3>& points, double radius,
                           const RunControl& control, double patch_radius) {
  PointGrid grid(radius);
  for (std::size_t i = 0; i < points.size(); ++i) grid.add(points[i], static_cast<int>(i));
  const int per_point = 1 + (patch_radius > 0 ? kPatchSamples : 0);
  std::vector<FitSample> samples(points.size() * per_point);
  std::vector<double> residual(points.size(), -1), curvature(points.size(), 0);
  std::vector<std::uint8_t> kept(points.size(), 0);
  tbb::parallel_for(std::size_t(0), points.size(), [&](std::size_t i) {
    if (i % 4096 == 0) control.check();
    const Vec3 p = points[i];
    std::vector<Vec3> near;
    grid.for_each_within(p, radius, [&](int, Vec3 q) { near.push_back(q); });
    if (static_cast<int>(near.size()) < kMinNeighbours) return;
    Vec3 mean{0, 0, 0};
    for (const Vec3& q : near) mean = mean + q;
    mean = (1.0 / static_cast<double>(near.size())) * mean;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Vec3& q : near) {
      const Eigen::Vector3d d(q.x - mean.x, q.y - mean.y, q.z - mean.z);
      cov += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Matrix3d axes = eig.eigenvectors();  // ascending eigenvalues
    const Eigen::Vector3d n = axes.col(0), e1 = axes.col(2), e2 = axes.col(1);
    // The quadric w = a u^2 + b uv + c v^2 + d u + e v + f in that frame, by least squares.
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
    std::vector<std::array<double, 3>> local(near.size());
    for (std::size_t k = 0; k < near.size(); ++k) {
      const Eigen::Vector3d d(near[k].x - p.x, near[k].y - p.y, near[k].z - p.z);
      const double u = d.dot(e1) / radius, v = d.dot(e2) / radius, w = d.dot(n);
      local[k] = {u, v, w};
      Eigen::Matrix<double, 6, 1> m;
      m << u * u, u * v, v * v, u, v, 1;
      A += m * m.transpose();
      rhs += w * m;
    }
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> solve(A);
    if (solve.info() != Eigen::Success) return;
    const Eigen::Matrix<double, 6, 1> c = solve.solve(rhs);
    const auto height = [&](double u, double v) {
      return c(0) * u * u + c(1) * u * v + c(2) * v * v + c(3) * u + c(4) * v + c(5);
    };
    double rss = 0;
    for (const auto& [u, v, w] : local) rss += (w - height(u, v)) * (w - height(u, v));
    residual[i] = std::sqrt(rss / static_cast<double>(near.size() - 6));
    curvature[i] = std::abs(c(0) + c(2)) / (radius * radius);  // w = k u^2 / 2 per direction
    // The area a point stands for: the disc of the neighbourhood shared by its points.
    const double area = std::numbers::pi * radius * radius / static_cast<double>(near.size());
    const Vec3 normal{n(0), n(1), n(2)}, u_axis{e1(0), e1(1), e1(2)}, v_axis{e2(0), e2(1), e2(2)};
    // The quadric's unit normal at (u, v) (u, v in units of `radius`, its height in lengths).
    const auto normal_at = [&](double u, double v) {
      const double wu = (2 * c(0) * u + c(1) * v + c(3)) / radius,
                   wv = (c(1) * u + 2 * c(2) * v + c(4)) / radius;
      return normalized(normal - wu * u_axis - wv * v_axis);
    };
    // The quadric's normal, not the plane's: on a sphere's evenly spread points the plane of a
    // neighbourhood tilts by up to 0.013 rad, the quadric's by 2e-4 (PointFit test).
    samples[i * per_point] = {p, normal_at(0, 0), area / per_point};
    // The quadric's points on a ring around the point, with its normals: samples between the
    // points, where the fit had none (its penalty acts only at samples).
    for (int k = 1; k < per_point; ++k) {
      const double angle = 2 * std::numbers::pi * (k - 1) / kPatchSamples;
      const double u = patch_radius / radius * std::cos(angle),
                   v = patch_radius / radius * std::sin(angle);
      const Vec3 q = p + (radius * u) * u_axis + (radius * v) * v_axis + height(u, v) * normal;
      samples[i * per_point + k] = {q, normal_at(u, v), area / per_point};
    }
    kept[i] = 1;
  });
  PointSamples out;
  std::vector<double> residuals, curvatures;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (kept[i]) {
      for (int k = 0; k < per_point; ++k) out.samples.push_back(samples[i * per_point + k]);
      residuals.push_back(residual[i]);
      curvatures.push_back(curvature[i]);
    }
  auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  if (!residuals.empty()) {
    out.noise = median(residuals);
    out.typical_curvature = median(curvatures);
  }
  return out;
}

}  // namespace ridges
