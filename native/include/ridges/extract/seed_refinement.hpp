// Refining the seeds the loops found: Newton for critical points of a principal curvature, and
// regula falsi for where phi_i changes sign between two samples.
#pragma once

#include <optional>

#include "ridges/extract/seeds.hpp"
#include "ridges/surface/monge_jet.hpp"

namespace ridges {

// grad_S k1 = b0 t1 + b1 t2, grad_S k2 = b2 t1 + b3 t2: independent of the orientation of t1, t2.
Vec3 curvature_gradient(const MongeJet& m, Curvature c);

// The Hessian of k_i on the surface in the frame (t1, t2), from the jet's own coefficients
// (second-order perturbation of the shape operator of the Monge form): with d = k1 - k2,
//   k1: xx c0 - 3 k1^3 + 2 b1^2 / d, xy c1 + 2 b1 b2 / d, yy c2 - k1 k2^2 + 2 b2^2 / d;
//   k2: xx c2 - k2 k1^2 - 2 b1^2 / d, xy c3 - 2 b1 b2 / d, yy c4 - 3 k2^3 - 2 b2^2 / d.
// (Along the lines of curvature the frame turns by b1 / d and b2 / d per unit length, which
// makes DESIGN.md's 3 b1^2 and 3 b1 b2 of P_i and of grad phi_i.) Undefined at umbilics.
struct CurvatureHessian {
  double xx = 0, xy = 0, yy = 0;
};
CurvatureHessian curvature_hessian(const MongeJet& m, Curvature c);

// Newton on grad_S k_i = 0 with the Hessian above as Jacobian (one jet per step: a
// finite-difference Jacobian took five, and a fifth of a CT head's time), each iterate projected
// onto the surface. Empty unless it converges (step below `tolerance`) within `max_travel`.
std::optional<Vec3> locate_critical_point(const Surface& s, Vec3 start, Curvature c,
                                          double max_travel, double tolerance);

// A surface point near where phi of the seed's curvature vanishes between its two samples (three
// regula falsi steps, each projected onto the surface): the start for the ridge corrector, which
// converges from there (eight steps took a third of a CT head's tracing; after three, 100.00 % of
// its shown ridge length and the fandisk's lies within 0.5 % of the diagonal of what eight gave).
Vec3 refine_crossing(const Surface& s, const CrossingSeed& seed);

}  // namespace ridges
