// The confidence stage: how far each ridge and umbilic stands out of what the source's sampling
// can produce at its feature scale (DESIGN.md section 6, "confidence").
//
// A surface known to within `noise` (rms position error) and smoothed at feature scale L has
// third derivatives known to within about sigma = pass noise (2 pi / L)^3 / 2: noise of
// wavelength L, half of it passed, and of that the share `pass` a fit at L keeps of white noise
// at the samples' spacing e, pass = min(1, kAveragedSpacings e / L) (below that many spacings
// per feature all of it, above only about e / L: the fit averages it). phi and the umbilic
// cubic are third derivatives: a ridge point stands out when phi changes by more than sigma
// over half a feature across the ridge, z = |grad_S phi| L / 2 / sigma / sqrt(1 + (0.6 k L)^2)
// (where the ridge's own curvature k is large against 1 / L the noise bends with the surface:
// with vertex jitter, phi1's slope spread over the quarter of the ellipsoid where k1 is largest,
// up to 3 at the x tips, was 1.4 times the model without the term); an umbilic when its
// cubic |b| exceeds sigma in every direction, z = |b| iso / sigma (iso = Umbilic::isolation: on a
// line of umbilics k1 - k2 does not grow along it, and noise or the knot grid breaks it into
// beads, as on a fitted cylinder's rims). The confidence is 1 - exp(-z^2 / 2): 0.39 at one
// sigma, 0.86 at two, 0.99 at three. Where k1 - k2 is within the curvature noise
// pass noise (2 pi / L)^2 / 2 the principal directions, and with them phi, are noise too: a
// ridge point's confidence is also that of z = |k1 - k2| / that noise, and the seed stage counts
// such samples as umbilic (a meshed sphere is umbilic everywhere, not a net of ridges). A source
// that knows the noise of phi's slope itself (a volume's voxel noise through the B-spline's fourth
// derivatives) gives it: z = |grad_S phi| / slope_noise.
//
// Measured (bench_confidence_calibration, tests/test_confidence_model.cpp): the spread between
// fits of one ellipsoid meshed from grids shifted by random fractions of a voxel. With pass = 1
// the model was 3-25 times that spread at 12-42 edges per feature (the slope of phi2 about
// 0.3 L / e times, phi1's 0.12-0.2 L / e times) and 1.1-1.9 times it at 4-7 edges. 10 spacings
// keeps it at or above every measured spread (the closest: phi1's slope at 12.8 edges with
// vertex jitter, 1.06). The knot grid's own error is not in it (README, "Meshes").
//
// A fitted field's surface farther from its input than the fit's own "lost" distance
// (ExtractionOptions::input, input_proximity.hpp) is not the input's: ridge points and umbilics
// there have confidence 0, so they are hidden by default and kept with --min-confidence 0.
#pragma once

#include <memory>
#include <vector>

#include "ridges/extract/extraction_options.hpp"
#include "ridges/extract/extraction_result.hpp"

namespace ridges {

inline constexpr double kAveragedSpacings = 10;
// The mesh model's slope noise grows with the ridge's own curvature k (k1 or k2): sigma / (L / 2)
// times sqrt(1 + (kSlopeNoiseCurvature k L)^2).
inline constexpr double kSlopeNoiseCurvature = 0.6;

struct ConfidenceModel {
  double noise = 0;          // rms position error of the surface (0: exact)
  double feature_scale = 0;  // the scale its field was made for
  double slope_noise = 0;    // of |grad_S phi|; 0: sigma / (L / 2), the mesh model
  double spacing = 0;        // of the samples whose white noise it is (0: pass = 1)
  std::shared_ptr<const InputProximity> input = nullptr;  // where the input lies (null: all)
  bool exact() const { return !(noise > 0 && feature_scale > 0); }
  double pass() const;  // the share of the noise a fit at feature_scale keeps
  // Uncertainty of third derivatives (phi, b) at this scale.
  double third_derivative_noise() const;
  double curvature_noise() const;
  // Of |grad_S phi| at a ridge point of curvature k: slope_noise, else the mesh model above.
  double phi_slope_noise(double k) const;
  // A ridge point's: that of |grad_S phi| times that of |k1 - k2|; 1 for an exact surface.
  double point_confidence(double phi_slope, double separation, double k) const;
  // An umbilic's against the noise alone: that of its cubic's |b| times its isolation
  // (umbilic_geometry.hpp); 1 for an exact surface. Umbilic::confidence is this times on_input.
  double umbilic_confidence(const Umbilic& u) const;
  // 0 where the surface is farther from the input than `input` allows, or nearer its boundary,
  // else 1.
  double on_input(Vec3 p) const;
};

// The model of a run's options (noise, feature_scale, slope_noise, sample_spacing, input).
ConfidenceModel confidence_model(const ExtractionOptions& options);

double confidence_of(double z);

// Fills Ridge::point_confidence and Ridge::confidence (the length-weighted mean); 1 for an
// exact surface. Needs phi_slope per point (the tracer's). A ridge that passes between the input
// and surface off it (ConfidenceModel::on_input) is cut there into pieces of one side each, with
// ends EndReason::Boundary at the cuts and their own means and measures (classification.hpp,
// `diagonal`): what lies on the input is shown whole, what lies off it has confidence 0.
// Returns how many ridges had points off the input.
long long assess_ridges(std::vector<Ridge>& ridges, const ConfidenceModel& model,
                        double diagonal = 1);
// Returns how many umbilics are off the input.
long long assess_umbilics(std::vector<Umbilic>& umbilics, const ConfidenceModel& model);

}  // namespace ridges
