// The ridge function of one curvature at a point: phi_i = <grad_S k_i, t_i>, its surface gradient,
// and P_i (which decides the point's class, classification.hpp). phi's sign follows t_i, so a
// caller that walks along a ridge passes the previous t_i to keep one orientation.
#pragma once

#include "ridges/extract/extraction_result.hpp"
#include "ridges/surface/monge_jet.hpp"
#include "ridges/surface/surface.hpp"

namespace ridges {

struct RidgeJet {
  Vec3 position;
  MongeJet m;
  Vec3 t;        // principal direction of this ridge's curvature, oriented as asked
  double k = 0;  // this ridge's curvature, and the other one
  double k_other = 0;
  double phi = 0;  // derivative of k along t
  Vec3 grad_phi;   // surface gradient of phi (a tangent vector, sign consistent with t)
  double P = 0;    // P1 for max ridges, P2 for min ridges

  double separation() const { return k - k_other; }  // k1 - k2 (>= 0) or k2 - k1 (<= 0)
  // |phi| / |grad_S phi|: distance to the ridge to first order.
  double distance_estimate() const;
};

// The part that needs only the Monge jet at p: t, k, k_other, phi, P (grad_phi left zero).
RidgeJet ridge_values(const MongeJet& m, Vec3 p, Curvature c, const Vec3* orient);

// Full evaluation at p (on, or very near, the surface) from the Monge jet there, grad_phi
// included, analytic from the 4th-order jet (see ridge_jet.cpp); grad_phi is zero at umbilics.
RidgeJet ridge_jet(const MongeJet& m, Vec3 p, Curvature c, const Vec3* orient);

}  // namespace ridges
