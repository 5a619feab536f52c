// The confidence stage: how far each ridge and umbilic stands out of what the source's sampling
// can produce at its feature scale (DESIGN.md section 6, "confidence").
//
// A surface known to within `noise` (rms position error) and smoothed at feature scale L has
// third derivatives known to within about sigma = noise (2 pi / L)^3 / 2 (noise of wavelength L,
// half of it passed). phi and the umbilic cubic are third derivatives: a ridge point stands out
// when phi changes by more than sigma over half a feature across the ridge, z = |grad_S phi|
// L / 2 / sigma; an umbilic when its cubic |b| exceeds sigma, z = |b| / sigma. The confidence
// is 1 - exp(-z^2 / 2): 0.39 at one sigma, 0.86 at two, 0.99 at three. Where k1 - k2 is within
// the curvature noise noise (2 pi / L)^2 / 2 the principal directions, and with them phi, are
// noise too: a ridge point's confidence is also that of z = |k1 - k2| / that noise, and the seed
// stage counts such samples as umbilic (a meshed sphere is umbilic everywhere, not a net of
// ridges). A source that knows the noise of phi's slope itself (a volume's voxel noise through
// the B-spline's fourth derivatives) gives it: z = |grad_S phi| / slope_noise.
#pragma once

#include <vector>

#include "ridges/extract/extraction_result.hpp"

namespace ridges {

struct ConfidenceModel {
  double noise = 0;          // rms position error of the surface (0: exact)
  double feature_scale = 0;  // the scale its field was made for
  double slope_noise = 0;    // of |grad_S phi|; 0: sigma / (L / 2), the mesh model
  bool exact() const { return !(noise > 0 && feature_scale > 0); }
  // Uncertainty of third derivatives (phi, b) at this scale.
  double third_derivative_noise() const;
  double curvature_noise() const;
  // Of |grad_S phi|: slope_noise, else sigma over half a feature.
  double phi_slope_noise() const;
};

double confidence_of(double z);

// Fills Ridge::point_confidence and Ridge::confidence (the length-weighted mean); 1 for an
// exact surface. Needs phi_slope per point (the tracer's).
void assess_ridges(std::vector<Ridge>& ridges, const ConfidenceModel& model);
void assess_umbilics(std::vector<Umbilic>& umbilics, const ConfidenceModel& model);

}  // namespace ridges
