// Least-squares fit of a uniform B-spline field to oriented surface samples (Juttler & Felis
// 2002, "Least-squares fitting of algebraic spline surfaces"): the isosurface f = 0 follows the
// samples (value 0, gradient along the normal) while a third-derivative penalty at the feature
// scale removes what sampling puts into the field (facets, voxel steps). Third derivatives are
// what ridges are made of (phi = b0, b3), and quadrics have none, so the penalty leaves spheres
// and ellipsoids in place. The energy is rotation invariant; only the knot grid is not.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "ridges/field/coefficient_source.hpp"
#include "ridges/run_control.hpp"
#include "ridges/vec3.hpp"

namespace ridges {

// A point of the input surface. `normal` is unit and points where f grows (outward for a
// distance field whose interior is below); `weight` is the area it stands for.
struct FitSample {
  Vec3 position;
  Vec3 normal;
  double weight = 1;
};

// The coefficients of a field laid out as make_uniform_field lays them: coefficient (0, 0, 0) at
// `origin`, neighbours `spacing` apart, x fastest. Only the `free` ones change.
struct FitGrid {
  Index3 size{};
  double spacing = 1;
  Vec3 origin;
  int degree = 5;
  std::vector<double> values;      // start values (e.g. signed distances)
  std::vector<std::uint8_t> free;  // 1: fitted; 0: kept
};

struct SplineFitReport {
  int iterations = 0;
  double relative_residual = 0;
  // |f| / |grad f| at the samples after the fit (a first-order distance to the isosurface).
  double rms_offset = 0, max_offset = 0;
  // Share of the samples' weight farther than lost_fraction * feature_scale: parts of the input
  // the field could not follow (thinner than about the feature scale).
  double lost_share = 0;
  bool gave_up = false;  // stopped by SplineFitOptions::give_up: the offsets are those then
};

struct SplineFitOptions {
  // Size of the smallest feature that counts (model units): the penalty's length scale.
  double feature_scale = 1;
  // Weight of ((feature_scale / 2 pi)^3 |D^3 f|)^2 against f^2: 1 puts the cut-off wavelength
  // at about the feature scale.
  double smoothness = 1;
  // Weight of (feature_scale * (normal derivative - 1))^2: fixes the field's sign and scale only.
  // Normals of a mesh are less accurate than its vertices (a tangential gradient term that
  // trusted them gave 10x more spurious ridges on a meshed ellipsoid), so they count little.
  double unit_gradient = 1e-4;
  // Pull of each free coefficient toward its start value, as a fraction of what one sample
  // area of spacing^2 gives: keeps coefficients far from the samples near the distance field.
  // The distance field is axis-aligned and faceted, so less is better on smooth shapes: 1e-5
  // leaves the rotated meshed ellipsoid 8-29 ridges with 20-43 % of its min ridges on the true
  // ones (5 rotations at 100 and at 50 samples), 1e-6 7-14 and 33-58 %, 1e-7 6-11 and 44-75 %.
  // But flat faces then wander: an octahedron gets 3,855 ridges at 1e-6 against 1,434 at 1e-5
  // (and the rotated fandisk reproduces less at 1e-7). 0 is singular.
  double anchor = 1e-5;
  double lost_fraction = 0.25;
  int max_iterations = 80;
  double tolerance = 1e-4;  // relative residual of the normal equations
  // A caller that retries at a finer scale when the fit strays (lost parts, lost detail) can
  // stop a fit early: after each of `give_up_checks` iterations the offsets are measured, and
  // when give_up(report) says so (report.iterations tells which check) the fit ends there, with
  // SplineFitReport::gave_up. From a distance field the offsets after 20 iterations can still
  // be a third above the converged ones, after 30 within 5 % (fitted_field.hpp): give up with a
  // margin over the thresholds the retry uses.
  std::function<bool(const SplineFitReport&)> give_up;
  std::vector<int> give_up_checks = {20};
};

// The levels of the solver (nested iteration: each level starts from the next coarser one's
// solution). coarser_grid keeps every second coefficient (spacing doubled, same origin), all
// free (the fine level's narrow band is too narrow for the coarse level's wider basis);
// refine_grid sets the free coefficients of `fine` to the uniform dyadic refinement of `coarse`
// (odd degrees: the mask C(p+1, k) / 2^p centred on the nodes), which reproduces the coarse
// field away from the clamped ends.
FitGrid coarser_grid(const FitGrid& grid);
void refine_grid(const FitGrid& coarse, FitGrid& fine);

// Changes grid.values in place. Samples must lie at least degree/2 + 1 coefficients inside the
// grid. Throws ridges::Error for inconsistent input, ridges::Cancelled through `control`.
SplineFitReport fit_spline(FitGrid& grid, const std::vector<FitSample>& samples,
                           const SplineFitOptions& options, const RunControl& control = {});

}  // namespace ridges
