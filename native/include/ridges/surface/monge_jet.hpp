// Differential geometry of an isosurface at one point, from the field's partials up to order 4:
// normal, principal curvatures and directions, the Monge coefficients in the principal frame, the
// ridge functions phi_i and the ridge-type values P_i (../shared/DESIGN.md sections 1-3).
#pragma once

#include <array>

#include "ridges/field/field_jet.hpp"
#include "ridges/surface/surface.hpp"

namespace ridges {

// In the right-handed frame (t1, t2, normal), with the normal toward the interior, the surface is
//   z = (k1 x^2 + k2 y^2)/2 + (b0 x^3 + 3 b1 x^2 y + 3 b2 x y^2 + b3 y^3)/6
//     + (c0 x^4 + 4 c1 x^3 y + 6 c2 x^2 y^2 + 4 c3 x y^3 + c4 y^4)/24 + ...
// Orientation: t1's component of largest magnitude is positive, and t2 = normal x t1.
// At an umbilic (k1 == k2) t1 is an arbitrary tangent direction.
struct MongeJet {
  Vec3 normal, t1, t2;
  double k1 = 0, k2 = 0;
  std::array<double, 4> b{};
  std::array<double, 5> c{};
  double phi1 = 0, phi2 = 0;  // b0, b3: derivatives of k1 along t1 and of k2 along t2
  double P1 = 0, P2 = 0;      // second derivative of k_i along its line of curvature times
                              // (k1 - k2), resp. (k2 - k1)
  double gradient_norm = 0;
};

// False when the gradient is zero or not finite (no tangent plane).
bool compute_monge_jet(const FieldJet& jet, Interior interior, MongeJet& out);

// Evaluates the surface's field at p (which should lie on the surface) and computes the jet.
// Throws ridges::Error where the gradient vanishes.
MongeJet monge_jet_at(const Surface& surface, Vec3 p);

}  // namespace ridges
