#include "ridges/extract/confidence.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ridges/extract/input_proximity.hpp"

namespace ridges {

double ConfidenceModel::pass() const {
  return spacing > 0 ? std::min(1.0, kAveragedSpacings * spacing / feature_scale) : 1.0;
}

double ConfidenceModel::third_derivative_noise() const {
  return 0.5 * pass() * noise * std::pow(2 * std::numbers::pi / feature_scale, 3);
}

double ConfidenceModel::curvature_noise() const {
  return 0.5 * pass() * noise * std::pow(2 * std::numbers::pi / feature_scale, 2);
}

double ConfidenceModel::phi_slope_noise(double k) const {
  if (slope_noise > 0) return slope_noise;
  const double bend = kSlopeNoiseCurvature * k * feature_scale;
  return third_derivative_noise() / (0.5 * feature_scale) * std::sqrt(1 + bend * bend);
}

double ConfidenceModel::point_confidence(double phi_slope, double separation, double k) const {
  if (exact()) return 1;
  return confidence_of(phi_slope / phi_slope_noise(k)) *
         confidence_of(std::abs(separation) / curvature_noise());
}

double ConfidenceModel::on_input(Vec3 p) const {
  return !input || input->near(p) ? 1.0 : 0.0;
}

ConfidenceModel confidence_model(const ExtractionOptions& o) {
  return {o.noise, o.feature_scale, o.slope_noise, o.sample_spacing, o.input};
}

double confidence_of(double z) {
  return 1 - std::exp(-0.5 * z * z);
}

long long assess_ridges(std::vector<Ridge>& ridges, const ConfidenceModel& model) {
  const bool exact = model.exact();
  std::vector<char> off(ridges.size(), 0);
  // Ridges in parallel: finding the input near every point is most of this stage.
  tbb::parallel_for(std::size_t{0}, ridges.size(), [&](std::size_t index) {
    Ridge& r = ridges[index];
    const std::size_t n = r.points.size();
    r.confidence = 1;
    r.point_confidence.assign(n, 1.0);
    if (n == 0 || (exact && !model.input)) return;
    // Umbilic points (slope 0) take their neighbour's value, as their class does.
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t j = i;
      if (r.phi_slope[i] == 0 && n > 1) j = i + 1 < n ? i + 1 : i - 1;
      const double k = r.curvature == Curvature::Max ? r.k1[j] : r.k2[j];
      const double on = model.on_input(r.points[i]);
      if (on == 0) off[index] = 1;
      r.point_confidence[i] =
          on * (exact ? 1.0 : model.point_confidence(r.phi_slope[j], r.k1[j] - r.k2[j], k));
    }
    double sum = 0, length = 0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const double l = norm(r.points[i + 1] - r.points[i]);
      sum += 0.5 * l * (r.point_confidence[i] + r.point_confidence[i + 1]);
      length += l;
    }
    r.confidence = length > 0 ? sum / length : r.point_confidence[0];
  });
  return std::count(off.begin(), off.end(), 1);
}

long long assess_umbilics(std::vector<Umbilic>& umbilics, const ConfidenceModel& model) {
  const bool exact = model.exact();
  const double sigma = exact ? 0.0 : model.third_derivative_noise();
  long long off_input = 0;
  for (Umbilic& u : umbilics) {
    const double on = model.on_input(u.position);
    off_input += on == 0;
    u.confidence = on * (exact ? 1.0 : confidence_of(u.cubic / sigma));
  }
  return off_input;
}

}  // namespace ridges
