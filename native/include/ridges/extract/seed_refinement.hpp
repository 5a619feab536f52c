// Refining the seeds the loops found: Newton for critical points of a principal curvature, and
// regula falsi for where phi_i changes sign between two samples.
#pragma once

#include <optional>

#include "ridges/extract/seeds.hpp"
#include "ridges/surface/monge_jet.hpp"

namespace ridges {

// grad_S k1 = b0 t1 + b1 t2, grad_S k2 = b2 t1 + b3 t2: independent of the orientation of t1, t2.
Vec3 curvature_gradient(const MongeJet& m, Curvature c);

// Newton on grad_S k_i = 0 with a finite-difference Jacobian (step `fd`), each iterate projected
// onto the surface. Empty unless it converges (step below `tolerance`) within `max_travel`.
std::optional<Vec3> locate_critical_point(const Surface& s, Vec3 start, Curvature c,
                                          double max_travel, double tolerance, double fd);

// A surface point near where phi of the seed's curvature vanishes between its two samples (eight
// regula falsi steps, each projected onto the surface): the start for the ridge corrector.
Vec3 refine_crossing(const Surface& s, const CrossingSeed& seed);

}  // namespace ridges
