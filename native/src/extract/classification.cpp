#include "ridges/extract/classification.hpp"

#include <cmath>

namespace ridges {

PointClass classify_point(double k, double k_other, double P) {
  if (P >= 0) return PointClass::Hyperbolic;
  return std::abs(k) > std::abs(k_other) ? PointClass::Crest : PointClass::Elliptic;
}

namespace {

void classify_ridge(Ridge& r, double diagonal) {
  const bool max = r.curvature == Curvature::Max;
  const std::size_t n = r.points.size();
  r.point_class.resize(n);
  std::vector<double> sharpness_density(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double k = max ? r.k1[i] : r.k2[i], k_other = max ? r.k2[i] : r.k1[i];
    r.point_class[i] = classify_point(k, k_other, r.P[i]);
    sharpness_density[i] = k == k_other ? NAN : std::abs(r.P[i] / (k - k_other));
  }
  for (std::size_t i = 0; i < n; ++i)
    if (std::isnan(sharpness_density[i])) {
      const std::size_t nb = i == 0 ? std::min<std::size_t>(1, n - 1) : i - 1;
      sharpness_density[i] = std::isnan(sharpness_density[nb]) ? 0.0 : sharpness_density[nb];
      r.point_class[i] = r.point_class[nb];
    }
  r.length = r.strength = r.sharpness = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double ds = norm(r.points[i + 1] - r.points[i]);
    const double ka = std::abs(max ? r.k1[i] : r.k2[i]),
                 kb = std::abs(max ? r.k1[i + 1] : r.k2[i + 1]);
    r.length += ds;
    r.strength += 0.5 * (ka + kb) * ds;
    r.sharpness += 0.5 * (sharpness_density[i] + sharpness_density[i + 1]) * ds;
  }
  r.sharpness *= diagonal * diagonal;
}

}  // namespace

void classify_ridges(std::vector<Ridge>& ridges, double diagonal) {
  for (Ridge& r : ridges) classify_ridge(r, diagonal);
}

}  // namespace ridges
