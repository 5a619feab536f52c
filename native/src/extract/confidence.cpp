#include "ridges/extract/confidence.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ridges/extract/classification.hpp"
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
  return !input || (input->near(p) && !input->near_boundary(p)) ? 1.0 : 0.0;
}

ConfidenceModel confidence_model(const ExtractionOptions& o) {
  return {o.noise, o.feature_scale, o.slope_noise, o.sample_spacing, o.input};
}

double confidence_of(double z) {
  return 1 - std::exp(-0.5 * z * z);
}

namespace {

// Calls f on each of Ridge's per-point members (a pointer to it), points first.
template <typename F>
void for_each_point_array(F&& f) {
  f(&Ridge::points);
  f(&Ridge::point_class);
  f(&Ridge::k1);
  f(&Ridge::k2);
  f(&Ridge::residual);
  f(&Ridge::P);
  f(&Ridge::phi_slope);
  f(&Ridge::point_confidence);
}

// The points [first, last) of r as a ridge of their own, open; its ends at a cut are Boundary.
// Per-point arrays not as long as the points (not filled) stay empty.
Ridge piece_of(const Ridge& r, std::size_t first, std::size_t last) {
  Ridge out;
  out.curvature = r.curvature;
  for_each_point_array([&](auto member) {
    const auto& from = r.*member;
    if (from.size() == r.points.size())
      (out.*member).assign(from.begin() + first, from.begin() + last);
  });
  out.ends[0] = first == 0 && !r.closed ? r.ends[0] : EndReason::Boundary;
  out.ends[1] = last == r.points.size() && !r.closed ? r.ends[1] : EndReason::Boundary;
  return out;
}

// r cut where it passes between the input and surface that is not the input's (`on` per point),
// so that the part on the input keeps its own confidence and is shown, the rest is not. A closed
// ridge is opened at a cut first. Each piece keeps the points of one side.
std::vector<Ridge> cut_at_input(Ridge r, std::vector<char> on) {
  const std::size_t n = r.points.size();
  std::vector<Ridge> out;
  if (std::all_of(on.begin(), on.end(), [&](char c) { return c == on[0]; })) {
    out.push_back(std::move(r));
    return out;
  }
  if (r.closed) {
    // Drop the repeated last point, and start at the first point after a change of side.
    std::size_t start = 1;
    while (start < n && on[start] == on[start - 1]) ++start;
    const auto turn = [&](auto& v) {
      v.pop_back();
      std::rotate(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(start), v.end());
    };
    for_each_point_array([&](auto member) {
      if ((r.*member).size() == n) turn(r.*member);
    });
    turn(on);
  }
  std::size_t first = 0;
  for (std::size_t i = 1; i <= on.size(); ++i)
    if (i == on.size() || on[i] != on[first]) {
      out.push_back(piece_of(r, first, i));
      first = i;
    }
  return out;
}

double polyline_length(const std::vector<Vec3>& points) {
  double length = 0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) length += norm(points[i + 1] - points[i]);
  return length;
}

// The length-weighted mean of the points' confidences.
double mean_confidence(const Ridge& r) {
  double sum = 0, length = 0;
  for (std::size_t i = 0; i + 1 < r.points.size(); ++i) {
    const double l = norm(r.points[i + 1] - r.points[i]);
    sum += 0.5 * l * (r.point_confidence[i] + r.point_confidence[i + 1]);
    length += l;
  }
  return length > 0 ? sum / length : r.point_confidence[0];
}

}  // namespace

long long assess_ridges(std::vector<Ridge>& ridges, const ConfidenceModel& model, double diagonal) {
  const bool exact = model.exact();
  std::vector<std::vector<Ridge>> pieces(ridges.size());
  std::vector<char> off(ridges.size(), 0);
  // Ridges in parallel: finding the input near every point is most of this stage.
  tbb::parallel_for(std::size_t{0}, ridges.size(), [&](std::size_t index) {
    Ridge& r = ridges[index];
    const std::size_t n = r.points.size();
    r.confidence = 1;
    r.point_confidence.assign(n, 1.0);
    if (n == 0 || (exact && !model.input)) {
      pieces[index].push_back(std::move(r));
      return;
    }
    std::vector<char> on(n);
    // Umbilic points (slope 0) take their neighbour's value, as their class does.
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t j = i;
      if (r.phi_slope[i] == 0 && n > 1) j = i + 1 < n ? i + 1 : i - 1;
      const double k = r.curvature == Curvature::Max ? r.k1[j] : r.k2[j];
      on[i] = model.on_input(r.points[i]) > 0;
      r.point_confidence[i] =
          on[i] * (exact ? 1.0 : model.point_confidence(r.phi_slope[j], r.k1[j] - r.k2[j], k));
    }
    off[index] = std::find(on.begin(), on.end(), 0) != on.end();
    pieces[index] = cut_at_input(std::move(r), std::move(on));
    const bool cut = pieces[index].size() > 1;
    for (Ridge& piece : pieces[index]) {
      piece.confidence = mean_confidence(piece);
      // A stub left between two cuts, shorter than the radius, lies where the input ends or
      // the fit strays as much as the cut parts (Suzanne's eye sockets had a dozen).
      if (cut && piece.ends[0] == EndReason::Boundary && piece.ends[1] == EndReason::Boundary &&
          polyline_length(piece.points) < model.input->radius())
        piece.confidence = 0;
    }
  });
  const std::size_t traced = ridges.size();
  ridges.clear();
  for (std::vector<Ridge>& p : pieces)
    for (Ridge& r : p) ridges.push_back(std::move(r));
  // The pieces' lengths, strengths and sharpnesses.
  if (ridges.size() != traced) classify_ridges(ridges, diagonal);
  return std::count(off.begin(), off.end(), 1);
}

double ConfidenceModel::umbilic_confidence(const Umbilic& u) const {
  if (exact()) return 1;
  return confidence_of(u.cubic * u.isolation / third_derivative_noise());
}

long long assess_umbilics(std::vector<Umbilic>& umbilics, const ConfidenceModel& model) {
  long long off_input = 0;
  for (Umbilic& u : umbilics) {
    const double on = model.on_input(u.position);
    off_input += on == 0;
    u.confidence = on * model.umbilic_confidence(u);
  }
  return off_input;
}

}  // namespace ridges
