#include "ridges/extract/ridge_jet.hpp"

#include <cmath>

namespace ridges {

double RidgeJet::distance_estimate() const {
  const double g = norm(grad_phi);
  return g > 0 ? std::abs(phi) / g : INFINITY;
}

RidgeJet ridge_values(const MongeJet& m, Vec3 p, Curvature c, const Vec3* orient) {
  RidgeJet r;
  r.position = p;
  r.m = m;
  const bool max = c == Curvature::Max;
  r.t = max ? m.t1 : m.t2;
  r.k = max ? m.k1 : m.k2;
  r.k_other = max ? m.k2 : m.k1;
  r.phi = max ? m.phi1 : m.phi2;
  r.P = max ? m.P1 : m.P2;
  if (orient && dot(r.t, *orient) < 0) {
    r.t = -r.t;
    r.phi = -r.phi;
  }
  return r;
}

RidgeJet ridge_jet(const MongeJet& m, Vec3 p, Curvature c, const Vec3* orient) {
  RidgeJet out = ridge_values(m, p, c, orient);
  // Surface gradient of phi from the Monge jet (second order expansion of k_i and first order of
  // t_i in the principal frame, D = k1 - k2):
  //   d phi1 / d t1 = P1 / D,          d phi1 / d t2 = c1 + 3 b1 b2 / D,
  //   d phi2 / d t1 = c3 - 3 b1 b2 / D, d phi2 / d t2 = P2 / (k2 - k1).
  const double D = m.k1 - m.k2;
  if (!(D > 0)) {
    out.grad_phi = {};
    return out;
  }
  Vec3 g;
  if (c == Curvature::Max)
    g = (m.P1 / D) * m.t1 + (m.c[1] + 3 * m.b[1] * m.b[2] / D) * m.t2;
  else
    g = (m.c[3] - 3 * m.b[1] * m.b[2] / D) * m.t1 + (m.P2 / -D) * m.t2;
  // phi was negated if t was flipped against the jet's own direction; so is its gradient.
  const Vec3 own = c == Curvature::Max ? m.t1 : m.t2;
  out.grad_phi = dot(own, out.t) < 0 ? -g : g;
  return out;
}

}  // namespace ridges
