// The OpenVDB level sets behind mesh and point-cloud sources (for mesh_to_surface and
// `ridges convert`), and the surface source one of them becomes.
#pragma once

#include <openvdb/openvdb.h>

#include "ridges/fit/mesh_measures.hpp"
#include "ridges/readers/mesh_source.hpp"
#include "ridges/readers/source_defaults.hpp"

namespace ridges {

struct MeshGrid {
  openvdb::FloatGrid::Ptr grid;
  double iso = 0;
  std::vector<std::string> notices;
};

// Twice the largest distance of a point from the points' centroid: the model's size for every
// choice a fitted field makes, because it does not change when the input is rotated (the
// bounding box's longest side changes by up to sqrt 3, and with it the scale and the ridges).
double model_size(const std::vector<Vec3>& points);

// The feature scale and the knot spacing of a mesh's field (SourceSpec::scale, ::resolution;
// 0 chooses from the mesh). `size` is the model's rotation-invariant size (twice the largest
// distance of a vertex from the centroid), `longest` its bounding box's longest side (what
// --resolution counts voxels along).
inline constexpr double kEdgesPerFeature = 3;
inline constexpr double kNoiseShare = 0.05;
inline constexpr double kMaxNoise = 2e-3;  // of the size
inline constexpr double kMaxEdgesPerFeature = 25;
// A fit that leaves more than this share of the mesh far from its surface lost parts of it.
inline constexpr double kLostShare = 1e-3;
// A fit farther from the mesh (rms) than this many times its noise smoothed away real detail.
inline constexpr double kDetailRatio = 3;
// Voxels along the longest side of the distance fields of open meshes and point clouds.
inline constexpr int kDistanceFieldResolution = 128;
// The smallest feature that stands out of noise of this rms size on a surface of typical
// curvature kappa: where that noise, smoothed at L, puts less than kNoiseShare of kappa^2 into
// phi (confidence.hpp's model, inverted). 0 without noise or curvature.
double noise_feature_scale(double noise, double kappa);
// The fit's knot spacing for a feature scale: three knots per feature, within bounds; five
// where the feature spans at least kFineKnotSpacings sample spacings (`spacing`; 0: unknown),
// so that the knots stay at least 3 spacings apart and the samples the mesh's vertices.
// There the knot grid, not the samples, limits the fit: on the 100-sample meshed ellipsoid
// (20 edges per feature) its weak min ridge x = 0 was 85 % on the closed form when the fit had
// converged at three knots per feature (100 % only where the solver happened to stop), and is
// 100 % both at the stop and converged at 4.8-5 (nested iteration, spline_fit.cpp, converges it).
inline constexpr double kFineKnotSpacings = 15;
double knot_spacing(double feature, double size, double spacing = 0);
struct MeshScales {
  double feature = 0, voxel = 0;
  double spacing = 0;  // a mesh's median edge, for knot_spacing (0 for clouds: three knots)
  // The scale the noise asks for (noise_feature_scale, at most kMaxEdgesPerFeature spacings)
  // where the size/4 clamp cut it, at most kWidestFeature of the size; 0: not cut, the noise is
  // the kMaxNoise cap (no measure), or a cloud (mesh_scales sets it). fit_halving fits it when the
  // first fit holds and halving is possible (may_halve), and keeps it if it holds too.
  double wider = 0;
};
// A scale under the noise's leaves ridges the noise makes: the 50-sample meshed ellipsoid's
// noise asks for 1.91 (0.32 of its size); at the clamp (1.50) its weak min ridge x = 0 loops at
// a pole (78 % on the closed form, confidence 0.17, hidden), at 1.91 it is 100 % on (0.89).
// Starting there instead cost the meshes whose first fit strays anyway (Max Planck 1.15 ->
// 1.50 s, the kitten 1.21 -> 1.49 s) and rounded the 12-triangle cube (56 -> 117 ridges).
inline constexpr double kWidestFeature = 1.0 / 3;
// For samples `spacing` apart (a mesh's median edge, a cloud's point spacing) with `noise` on a
// surface of typical curvature `kappa`.
MeshScales sampled_scales(const SourceSpec& spec, double size, double longest, double spacing,
                          double noise, double kappa);
MeshScales mesh_scales(const SourceSpec& spec, double size, double longest,
                       const MeshMeasures& measures);
// The scale of a few spacings (the floor of sampled_scales): what a fit that lost parts retries
// with.
MeshScales finest_scales(double size, double spacing);
// The measured noise, at most kMaxNoise of the model (a few-face polyhedron has corners): the
// noise the scale and the fit's detail limit follow. The extraction's noise (LoadedSource::noise:
// the confidence, the flat and noise-umbilic seeds, the k1 = k2 note) takes it uncapped.
double mesh_noise(const MeshMeasures& measures, double size);

MeshGrid mesh_level_set(const TriangleMesh& mesh, const SourceSpec& spec,
                        const RunControl& control);
MeshGrid points_level_set(const std::vector<Vec3>& points, const SourceSpec& spec,
                          const RunControl& control);

// A level set as a surface source, with the kind's defaults (interior, flatness).
LoadedSource level_set_source(MeshGrid&& g, const SourceSpec& spec, SourceKind kind);

}  // namespace ridges
