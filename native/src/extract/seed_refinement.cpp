#include "ridges/extract/seed_refinement.hpp"

#include <cmath>

#include "ridges/extract/ridge_jet.hpp"
#include "ridges/surface/surface_projection.hpp"

namespace ridges {

Vec3 curvature_gradient(const MongeJet& m, Curvature c) {
  return c == Curvature::Max ? m.b[0] * m.t1 + m.b[1] * m.t2 : m.b[2] * m.t1 + m.b[3] * m.t2;
}

CurvatureHessian curvature_hessian(const MongeJet& m, Curvature c) {
  const double d = m.k1 - m.k2;
  const double b1 = m.b[1], b2 = m.b[2];
  if (c == Curvature::Max)
    return {m.c[0] - 3 * m.k1 * m.k1 * m.k1 + 2 * b1 * b1 / d, m.c[1] + 2 * b1 * b2 / d,
            m.c[2] - m.k1 * m.k2 * m.k2 + 2 * b2 * b2 / d};
  return {m.c[2] - m.k2 * m.k1 * m.k1 - 2 * b1 * b1 / d, m.c[3] - 2 * b1 * b2 / d,
          m.c[4] - 3 * m.k2 * m.k2 * m.k2 - 2 * b2 * b2 / d};
}

std::optional<Vec3> locate_critical_point(const Surface& s, Vec3 start, Curvature c,
                                          double max_travel, double tolerance) {
  Vec3 p = start;
  for (int it = 0; it < 25; ++it) {
    MongeJet m;
    if (!compute_monge_jet(s.field->evaluate(p, 4), s.interior, m)) return std::nullopt;
    const CurvatureHessian H = curvature_hessian(m, c);
    const double det = H.xx * H.yy - H.xy * H.xy;
    if (!(std::abs(det) > 0) || !std::isfinite(det)) return std::nullopt;
    const double r0 = c == Curvature::Max ? m.b[0] : m.b[2];
    const double r1 = c == Curvature::Max ? m.b[1] : m.b[3];
    const double dx = -(H.yy * r0 - H.xy * r1) / det;
    const double dy = -(-H.xy * r0 + H.xx * r1) / det;
    ProjectionResult r = try_project_to_surface(s, p + dx * m.t1 + dy * m.t2);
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
  for (int it = 0; it < 3; ++it) {
    const double mid = (lo * fhi - hi * flo) / (fhi - flo);
    ProjectionResult pr = try_project_to_surface(s, cs.a + mid * (cs.b - cs.a));
    if (!pr.point) break;
    guess = *pr.point;
    MongeJet m;
    if (!compute_monge_jet(s.field->evaluate(guess, 3), s.interior, m)) break;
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
