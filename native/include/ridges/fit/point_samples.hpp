// Samples of a point cloud for fit_spline: each point with the normal of the plane that best
// fits its neighbours (PCA, sign left to the caller, who orients them by a distance field), a
// weight of the area it stands for, and the cloud's noise: the median rms residual of local
// quadric fits (smooth curvature leaves none, scanner jitter does).
#pragma once

#include <vector>

#include "ridges/fit/spline_fit.hpp"
#include "ridges/run_control.hpp"

namespace ridges {

struct PointSamples {
  std::vector<FitSample> samples;  // points with too few neighbours are left out
  double noise = 0;
  double typical_curvature = 0;  // median |mean curvature| of the quadrics
};

// Neighbours are the points within `radius` (a few point spacings). With `patch_radius` > 0
// each point also gives six samples of its quadric on a ring of that radius around it (their
// normals the quadric's), sharing its weight. Throws ridges::Cancelled through `control`.
PointSamples sample_points(const std::vector<Vec3>& points, double radius,
                           const RunControl& control = {}, double patch_radius = 0);

}  // namespace ridges
