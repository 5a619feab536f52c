#include "ridges/extract/ridge_jet.hpp"

#include <cmath>

namespace ridges {

PointClass RidgeJet::point_class() const {
  if (P >= 0) return PointClass::Hyperbolic;
  return std::abs(k) > std::abs(k_other) ? PointClass::Crest : PointClass::Elliptic;
}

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

bool evaluate_ridge_jet(const Surface& s, Vec3 p, Curvature c, const Vec3* orient, double fd_step,
                        RidgeJet& out) {
  MongeJet m;
  if (!compute_monge_jet(s.field->evaluate(p, 4), s.interior, m)) return false;
  out = ridge_values(m, p, c, orient);
  const Vec3 across = cross(m.normal, out.t);
  double phi_side[2];
  for (int side = 0; side < 2; ++side) {
    const Vec3 q = p + (side ? -fd_step : fd_step) * across;
    MongeJet mq;
    if (!compute_monge_jet(s.field->evaluate(q, 4), s.interior, mq)) return false;
    phi_side[side] = ridge_values(mq, q, c, &out.t).phi;
  }
  const double sep = out.separation();
  const double along = sep != 0 ? out.P / sep : 0.0;
  const double across_derivative = (phi_side[0] - phi_side[1]) / (2 * fd_step);
  out.grad_phi = along * out.t + across_derivative * across;
  return true;
}

}  // namespace ridges
