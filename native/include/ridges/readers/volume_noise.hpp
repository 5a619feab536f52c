// How much of a voxel volume's field is noise (issue 11, confidence for scans): the voxels'
// white noise, measured from the data, passed through the B-spline kernel to the field's second
// and third derivatives and divided by the field's gradient at the isosurface, becomes the
// surface's curvature and third-derivative noise: the ConfidenceModel (confidence.hpp) of the
// volume, as a (noise, feature scale) pair.
#pragma once

#include "ridges/field/bspline_field.hpp"
#include "ridges/field/dense_grid.hpp"
#include "ridges/readers/load_source.hpp"

namespace ridges {

// Standard deviation of the voxels' noise: per voxel near the isosurface (its 3x3x3 block
// straddles `iso`), the rms residual of a least-squares quadratic over the block (17 degrees of
// freedom: smooth signal, edges included up to second order, leave little); the median over
// those voxels, corrected to the chi-square median. 0 when no block straddles the isosurface.
double voxel_noise(const DenseGrid& grid, double iso);

struct VolumeNoise {
  double voxel_sigma = 0;     // the white noise per voxel of VoxelNoiseSample
  double measured_sigma = 0;  // voxel_noise
  Vec3 block_width{1, 1, 1};  // and over block means (VoxelNoiseSample)
  double block_white = 0;
  double gradient = 0;         // median |grad f| at the isosurface
  double curvature_sigma = 0;  // noise of the surface's curvatures
  double third_sigma = 0;      // noise of its third derivatives (phi, the umbilic cubic)
  double slope_sigma = 0;      // noise of phi's slope (fourth derivatives)
  // The ConfidenceModel with these sigmas: L = 2 pi curvature / third, noise = 2 curvature
  // (L / 2 pi)^2 (0 and 0: exact, when the voxels show no noise).
  double feature_scale = 0, noise = 0;
};

// What volume_noise needs of the voxels as read: their noise and where the field's gradient is
// measured (voxel centres next to the isosurface, at most about 4000). Taken before the voxels
// become the field's coefficients, so that they need not be kept beside them.
//
// Scanners correlate their noise (a CT's reconstruction kernel), so it does not average away as
// white noise would: the CT head's is 73 at single voxels and 139 over 2x2x2 block means, where
// white noise would leave 26. A field smoothed over several voxels (--scale) keeps that slower
// noise, so it is measured again over block means of about the smoothing's width
// (noise_block_width) and taken as the white noise per voxel that would leave as much there (block
// sigma times sqrt(voxels per block)) where that is more. White noise gives the same either way.
struct VoxelNoiseSample {
  double voxel_sigma = 0;     // the white noise per voxel the model passes through the kernel
  double measured_sigma = 0;  // voxel_noise of the voxels themselves
  Vec3 block_width{1, 1, 1};  // voxels per block mean measured too (1 x 1 x 1: none)
  double block_white = 0;     // the white noise per voxel that leaves as much there
  Vec3 spacing{1, 1, 1};
  std::vector<Vec3> points;
};
// The blocks' width (voxels, fractional) along each axis: 1 plus kNoiseBlockWidth times what the
// blur adds to the standard deviation of the B-spline kernel (so 1, the single-voxel measure of
// the volume as given, where there is no blur, and no jump where a blur starts). With 2 the
// model is 0.52-1.27 times the Monte Carlo spread of the field's second to fourth derivatives
// over white noise blurred by 1 and 2 voxels and smoothed by 1.5 and 3 (from single voxels:
// 0.005-0.09), and 0.90-0.96 over white noise (test_volume_noise.cpp). It counts the structure
// a quadratic over 3 block means cannot follow as noise too (thin bone, sharp edges at an
// angle): the CT head's 139, 140, 143 over 2, 3, 4 voxel blocks do not fall as correlated noise
// alone would, so part of what it hides at large scales is fine structure, not noise.
inline constexpr double kNoiseBlockWidth = 2;
// The block measure counts where it is more than this times the single voxels' (white noise's
// two measures scatter by a few per cent).
inline constexpr double kCorrelatedMargin = 1.1;
Vec3 noise_block_width(int degree, const Vec3& blur);
VoxelNoiseSample sample_voxel_noise(const DenseGrid& raw, double iso, Vec3 block_width = {1, 1, 1});

// `raw`: the voxels as read (their noise is measured there); `blur`: the Gaussian (standard
// deviations in voxels per axis) that smoothed them into the field's coefficients.
VolumeNoise volume_noise(const VoxelNoiseSample& raw, const BSplineField& field, double iso,
                         int degree, const Vec3& blur = {0, 0, 0});
VolumeNoise volume_noise(const DenseGrid& raw, const BSplineField& field, double iso, int degree,
                         const Vec3& blur = {0, 0, 0});

// Sets the source's noise model from `noise`, at two sigma (phi's zero crossings, umbilic
// cubics and k1 - k2 of pure noise have Rayleigh-distributed sizes: at one sigma a ridge of
// noise would average confidence 0.5 and the default threshold keep half of them; at two it
// averages 0.2 and 6 % of its points pass 0.5), with a notice saying what was measured.
void weigh_by_noise(LoadedSource& source, const VolumeNoise& noise);

// Per-axis standard deviations (voxels) of the Gaussian that, with the degree's B-spline kernel,
// smooths at feature scale L: total sigma L / 2 pi (the mesh fit's cut-off), of which the
// B-spline gives sqrt((degree + 1) / 12) knots. Axes with coarser voxels get less (anisotropic
// spacing honoured); 0 where the B-spline alone is already that smooth.
Vec3 scale_blur(const Vec3& spacing, double feature_scale, int degree);

// The means of whole blocks of `block` voxels, each at its block's centre (a last partial block
// is dropped): what a scanner with voxels that many times larger would record.
DenseGrid block_means(const DenseGrid& grid, const Index3& block);

// The grid's values convolved with that Gaussian (separable, truncated at 3 sigma, edges
// clamped). Throws ridges::Error when the kernel would be wider than the grid.
void blur_grid(DenseGrid& grid, const Vec3& blur);

}  // namespace ridges
