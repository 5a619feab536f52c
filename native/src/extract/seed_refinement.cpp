#include "ridges/extract/seed_refinement.hpp"

#include <cmath>

#include "ridges/extract/ridge_jet.hpp"
#include "ridges/surface/surface_projection.hpp"

namespace ridges {

Vec3 curvature_gradient(const MongeJet& m, Curvature c) {
  return c == Curvature::Max ? m.b[0] * m.t1 + m.b[1] * m.t2 : m.b[2] * m.t1 + m.b[3] * m.t2;
}

std::optional<Vec3> locate_critical_point(const Surface& s, Vec3 start, Curvature c,
                                          double max_travel, double tolerance, double fd) {
  Vec3 p = start;
  for (int it = 0; it < 25; ++it) {
    MongeJet m;
    if (!compute_monge_jet(s.field->evaluate(p, 4), s.interior, m)) return std::nullopt;
    const Vec3 e[2] = {m.t1, m.t2};
    const Vec3 g = curvature_gradient(m, c);
    double J[2][2];
    for (int col = 0; col < 2; ++col) {
      MongeJet mp, mm;
      if (!compute_monge_jet(s.field->evaluate(p + fd * e[col], 4), s.interior, mp) ||
          !compute_monge_jet(s.field->evaluate(p - fd * e[col], 4), s.interior, mm))
        return std::nullopt;
      const Vec3 dg = (1.0 / (2 * fd)) * (curvature_gradient(mp, c) - curvature_gradient(mm, c));
      J[0][col] = dot(dg, e[0]);
      J[1][col] = dot(dg, e[1]);
    }
    const double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    if (!(std::abs(det) > 0)) return std::nullopt;
    const double r0 = dot(g, e[0]), r1 = dot(g, e[1]);
    const double dx = -(J[1][1] * r0 - J[0][1] * r1) / det;
    const double dy = -(-J[1][0] * r0 + J[0][0] * r1) / det;
    ProjectionResult r = try_project_to_surface(s, p + dx * e[0] + dy * e[1]);
    if (!r.point) return std::nullopt;
    p = *r.point;
    if (norm(p - start) > max_travel) return std::nullopt;
    if (std::hypot(dx, dy) < tolerance) return p;
  }
  return std::nullopt;
}

Vec3 refine_crossing(const Surface& s, const CrossingSeed& cs) {
  double lo = 0, hi = 1, flo = cs.phi_a, fhi = cs.phi_b;
  Vec3 guess = 0.5 * (cs.a + cs.b);
  for (int it = 0; it < 8; ++it) {
    const double mid = (lo * fhi - hi * flo) / (fhi - flo);
    ProjectionResult pr = try_project_to_surface(s, cs.a + mid * (cs.b - cs.a));
    if (!pr.point) break;
    guess = *pr.point;
    MongeJet m;
    if (!compute_monge_jet(s.field->evaluate(guess, 4), s.interior, m)) break;
    const double phi = ridge_values(m, guess, cs.curvature, &cs.orient).phi;
    if ((phi < 0) == (flo < 0)) {
      lo = mid;
      flo = phi;
    } else {
      hi = mid;
      fhi = phi;
    }
  }
  return guess;
}

}  // namespace ridges
