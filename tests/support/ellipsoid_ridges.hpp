// How well a result matches the closed-form ridges of the ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2
// = 1, a > b > c (DESIGN.md section 4): the three principal ellipses; z = 0 and the arcs of
// y = 0 through (0, 0, +-c) are max ridges, x = 0 and the arcs of y = 0 through (+-a, 0, 0) min
// ridges; the four umbilics split y = 0.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <numbers>
#include <vector>

#include "ridges/extract/extraction_result.hpp"

namespace ridges::test {

struct EllipsoidMatch {
  std::size_t ridges = 0;
  double length_on[2] = {0, 0};  // [max, min]: fraction of result length within tolerance
  double covered[2] = {0, 0};    // fraction of closed-form length with a result point near
  std::size_t umbilics_near = 0, umbilics_spurious = 0;
  double worst_umbilic = 0;  // largest distance of a true umbilic to the nearest found one
};

class EllipsoidRidges {
 public:
  EllipsoidRidges(double a, double b, double c) : a_(a), b_(b), c_(c) {
    ux_ = a * std::sqrt((a * a - b * b) / (a * a - c * c));
    uz_ = c * std::sqrt((b * b - c * c) / (a * a - c * c));
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
      const double t = 2 * std::numbers::pi * (i + 0.5) / n;
      const double ct = std::cos(t), st = std::sin(t);
      curve_[0].push_back({a * ct, b * st, 0});  // z = 0: max
      curve_[1].push_back({0, b * ct, c * st});  // x = 0: min
      const Vec3 y0{a * ct, 0, c * st};          // y = 0: split at the umbilics
      curve_[std::abs(c * st) > uz_ ? 0 : 1].push_back(y0);
    }
  }

  std::vector<Vec3> umbilics() const {
    return {{ux_, 0, uz_}, {-ux_, 0, uz_}, {ux_, 0, -uz_}, {-ux_, 0, -uz_}};
  }
  double diagonal() const { return 2 * std::sqrt(a_ * a_ + b_ * b_ + c_ * c_); }

  // A result of the ellipsoid moved by x -> R x + t, moved back into its frame.
  template <typename Rotation>
  static void move_back(ExtractionResult& r, const Rotation& R, Vec3 t) {
    for (Ridge& ridge : r.ridges)
      for (Vec3& p : ridge.points) p = R.apply_inverse(p - t);
    for (Umbilic& u : r.umbilics) u.position = R.apply_inverse(u.position - t);
  }

  // The standard measure: tolerance 0.5 % of the diagonal, umbilics within 1 %.
  EllipsoidMatch match(const ExtractionResult& r) const {
    return match(r, 0.005 * diagonal(), 0.01 * diagonal());
  }

  // Result points in the ellipsoid's frame; `tolerance` and `umbilic_tolerance` as lengths.
  // With `where`, only the closed-form ridges and umbilics where it holds are to be found (a
  // piece of the ellipsoid).
  EllipsoidMatch match(const ExtractionResult& r, double tolerance, double umbilic_tolerance,
                       const std::function<bool(Vec3)>& where = {}) const {
    EllipsoidMatch m;
    m.ridges = r.ridges.size();
    double total[2] = {0, 0}, near[2] = {0, 0};
    std::vector<std::pair<Vec3, Vec3>> found[2];  // segments: points can be far apart
    for (const Ridge& ridge : r.ridges) {
      const int k = ridge.curvature == Curvature::Max ? 0 : 1;
      for (std::size_t i = 0; i + 1 < ridge.points.size(); ++i) {
        const Vec3 mid = 0.5 * (ridge.points[i] + ridge.points[i + 1]);
        const double len = norm(ridge.points[i + 1] - ridge.points[i]);
        total[k] += len;
        if (distance(mid, curve_[k]) < tolerance) near[k] += len;
      }
      for (std::size_t i = 0; i + 1 < ridge.points.size(); ++i)
        found[k].push_back({ridge.points[i], ridge.points[i + 1]});
    }
    for (int k = 0; k < 2; ++k) {
      m.length_on[k] = total[k] > 0 ? near[k] / total[k] : 0;
      std::size_t hit = 0, count = 0;
      for (const Vec3& q : curve_[k]) {
        if (where && !where(q)) continue;
        ++count;
        const bool near_one = segment_distance(q, found[k]) < tolerance;
        hit += near_one;
        if (!near_one && std::getenv("RIDGES_DEBUG_COVER"))
          std::fprintf(stderr, "uncovered %s (%.2f %.2f %.2f)\n", k ? "min" : "max", q.x, q.y, q.z);
      }
      m.covered[k] = count == 0 ? 0 : static_cast<double>(hit) / count;
    }
    std::vector<Vec3> us;
    for (const Umbilic& u : r.umbilics) us.push_back(u.position);
    std::vector<Vec3> truth;
    for (const Vec3& u : umbilics())
      if (!where || where(u)) truth.push_back(u);
    for (const Vec3& u : truth) m.worst_umbilic = std::max(m.worst_umbilic, distance(u, us));
    for (const Vec3& u : us)
      (distance(u, truth) < umbilic_tolerance ? m.umbilics_near : m.umbilics_spurious)++;
    return m;
  }

 private:
  static double segment_distance(Vec3 p, const std::vector<std::pair<Vec3, Vec3>>& set) {
    double best = INFINITY;
    for (const auto& [a, b] : set) {
      const Vec3 ab = b - a;
      const double l2 = dot(ab, ab);
      const double t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
      best = std::min(best, norm(p - (a + t * ab)));
    }
    return best;
  }
  static double distance(Vec3 p, const std::vector<Vec3>& set) {
    double best = INFINITY;
    for (const Vec3& q : set) best = std::min(best, norm(p - q));
    return best;
  }
  double a_, b_, c_, ux_ = 0, uz_ = 0;
  std::vector<Vec3> curve_[2];
};

}  // namespace ridges::test
