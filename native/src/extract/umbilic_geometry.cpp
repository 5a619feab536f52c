#include "ridges/extract/umbilic_geometry.hpp"
#include "ridges/extract/loop_turning.hpp"

#include <cmath>

#include "ridges/surface/monge_jet.hpp"
#include "ridges/surface/surface_projection.hpp"

namespace ridges {

namespace {}  // namespace

std::optional<Vec3> locate_umbilic(const Surface& s, Vec3 start, double max_travel,
                                   double tolerance) {
  Vec3 p = start;
  // Degenerate umbilics (singular Jacobian) converge only linearly: allow enough iterations.
  for (int it = 0; it < 100; ++it) {
    MongeJet m;
    if (!compute_monge_jet(s.field->evaluate(p, 3), s.interior, m)) return std::nullopt;
    const double scale = std::abs(m.k1) + std::abs(m.k2) + 1e-300;
    if (m.k1 - m.k2 < 1e-13 * scale) return p;
    const double j11 = m.b[0] - m.b[2], j12 = m.b[1] - m.b[3];
    const double j21 = 2 * m.b[1], j22 = 2 * m.b[2];
    const double det = j11 * j22 - j12 * j21;
    if (!(std::abs(det) > 0)) return std::nullopt;
    const double d1 = m.k1 - m.k2;
    // Solve J (dx, dy) = -(d1, 0).
    const double dx = -d1 * j22 / det, dy = d1 * j21 / det;
    const double step = std::hypot(dx, dy);
    ProjectionResult r = try_project_to_surface(s, p + dx * m.t1 + dy * m.t2);
    if (!r.point) return std::nullopt;
    p = *r.point;
    if (norm(p - start) > max_travel) return std::nullopt;
    if (step < tolerance) return p;
  }
  return std::nullopt;
}

std::vector<UmbilicRay> umbilic_rays(const Surface& s, Vec3 position, double radius) {
  std::vector<UmbilicRay> out;
  MongeJet m0;
  if (!compute_monge_jet(s.field->evaluate(position, 2), s.interior, m0)) return out;
  const Vec3 e1 = m0.t1, e2 = m0.t2;
  // Circle points in the tangent plane, not projected: phi off the surface is that of the level
  // set through the point, close enough to locate the sign changes; the corrector then puts each
  // seed on the surface.
  auto circle_point = [&](double theta) {
    return position + radius * (std::cos(theta) * e1 + std::sin(theta) * e2);
  };
  // The circle's samples serve both curvatures: their jets are computed once.
  const int samples = 90;
  std::vector<std::optional<MongeJet>> sampled(samples);
  for (int i = 0; i < samples; ++i) {
    MongeJet m;
    if (compute_monge_jet(s.field->evaluate(circle_point(2 * M_PI * i / samples), 3), s.interior,
                          m))
      sampled[i] = m;
  }
  for (Curvature c : {Curvature::Max, Curvature::Min}) {
    const bool max = c == Curvature::Max;
    // phi with t carried continuously from `t`, from a jet.
    auto oriented_phi = [&](const MongeJet& m, Vec3& t) {
      Vec3 tn = max ? m.t1 : m.t2;
      double phi = max ? m.phi1 : m.phi2;
      if (dot(tn, t) < 0) {
        tn = -tn;
        phi = -phi;
      }
      t = tn;
      return phi;
    };
    auto phi_at = [&](double theta, Vec3& t) -> std::optional<double> {
      MongeJet m;
      if (!compute_monge_jet(s.field->evaluate(circle_point(theta), 3), s.interior, m))
        return std::nullopt;
      return oriented_phi(m, t);
    };
    // Sample i of the loop (i = samples revisits sample 0).
    auto sample_phi = [&](int i, Vec3& t) -> std::optional<double> {
      const std::optional<MongeJet>& m = sampled[i % samples];
      if (!m) return std::nullopt;
      return oriented_phi(*m, t);
    };
    if (!sampled[0]) continue;
    // Start with the direction found at the first sample.
    Vec3 t_prev = max ? sampled[0]->t1 : sampled[0]->t2;
    std::optional<double> prev = sample_phi(0, t_prev);
    for (int i = 1; i <= samples && prev; ++i) {
      const double th0 = 2 * M_PI * (i - 1) / samples, th1 = 2 * M_PI * i / samples;
      Vec3 t_cur = t_prev;
      const std::optional<double> cur = sample_phi(i, t_cur);
      if (!cur) break;
      if ((*cur < 0) != (*prev < 0)) {
        // Regula falsi (Illinois) in theta, carrying t from the bracket's start, to a bracket
        // of 1/4096 of a sample step (the tracer's corrector then puts the seed on the ridge):
        // 4-6 evaluations where bisection took 12 (rays were a third of a CT head's umbilics).
        double a = th0, b = th1, fa = *prev, fb = *cur;
        Vec3 ta = t_prev;
        const double tolerance = (th1 - th0) / 4096;
        int kept = 0;  // which end stayed at the last step: -1 b, +1 a (Illinois halves it)
        for (int k = 0; k < 12 && b - a > tolerance; ++k) {
          double mid = (a * fb - b * fa) / (fb - fa);
          if (!(mid > a && mid < b)) mid = 0.5 * (a + b);
          Vec3 tm = ta;
          const std::optional<double> fm = phi_at(mid, tm);
          if (!fm) break;
          if ((*fm < 0) == (fa < 0)) {
            a = mid;
            fa = *fm;
            ta = tm;
            if (kept == -1) fb *= 0.5;
            kept = -1;
          } else {
            b = mid;
            fb = *fm;
            if (kept == 1) fa *= 0.5;
            kept = 1;
          }
          if (*fm == 0) a = b = mid;
        }
        out.push_back({c, circle_point(0.5 * (a + b)), ta});
      }
      prev = cur;
      t_prev = t_cur;
    }
  }
  return out;
}

double umbilic_isolation(const std::array<double, 4>& b) {
  // Near the umbilic the Hessian of the Monge height is k I plus the cubic's linear part; its
  // traceless part (A, B), whose length is (k1 - k2) / 2, is J (x, y) with this J.
  const double j00 = 0.5 * (b[0] - b[2]), j01 = 0.5 * (b[1] - b[3]), j10 = b[1], j11 = b[2];
  const double det = j00 * j11 - j01 * j10;
  const double sum = j00 * j00 + j01 * j01 + j10 * j10 + j11 * j11;  // s_max^2 + s_min^2
  const double root = std::sqrt(std::max(0.0, sum * sum - 4 * det * det));
  const double smax2 = 0.5 * (sum + root);
  return smax2 > 0 ? std::abs(det) / smax2 : 0.0;  // s_min / s_max = |det| / s_max^2
}

Umbilic classify_umbilic(const Surface& s, Vec3 position, double radius) {
  Umbilic u;
  u.position = position;
  MongeJet m0;
  if (!compute_monge_jet(s.field->evaluate(position, 3), s.interior, m0)) return u;
  u.k = 0.5 * (m0.k1 + m0.k2);
  const Vec3 e1 = m0.t1, e2 = m0.t2;  // any tangent frame at the umbilic

  // Walk a loop around the umbilic; psi = angle of t1 in (e1, e2), a line field (mod pi).
  const int samples = 48;
  std::vector<double> psi(samples);
  int radial_changes = 0;
  double prev_radial = 0;
  for (int i = 0; i <= samples; ++i) {
    const double theta = 2 * M_PI * (i % samples) / samples;
    const Vec3 start = position + radius * (std::cos(theta) * e1 + std::sin(theta) * e2);
    ProjectionResult r = try_project_to_surface(s, start);
    MongeJet m;
    if (!r.point || !compute_monge_jet(s.field->evaluate(*r.point, 2), s.interior, m)) return u;
    const double angle = std::atan2(dot(m.t1, e2), dot(m.t1, e1));
    if (i < samples) psi[i] = angle;
    // sin(2 psi - 2 theta) vanishes where t1 or t2 points radially.
    const double radial = std::sin(2 * angle - 2 * theta);
    if (i > 0 && (radial < 0) != (prev_radial < 0)) ++radial_changes;
    prev_radial = radial;
  }
  const double turning = loop_turning(psi, M_PI).total;
  const double index = turning / (2 * M_PI);
  const std::array<double, 4>& b = m0.b;
  u.cubic = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3]);
  u.isolation = umbilic_isolation(b);
  const double delta = 4 * (b[0] * b[2] - b[1] * b[1]) * (b[1] * b[3] - b[2] * b[2]) -
                       (b[0] * b[3] - b[1] * b[2]) * (b[0] * b[3] - b[1] * b[2]);
  if (std::abs(index - 0.5) < 0.1) {
    u.index = 0.5;
    u.kind = radial_changes <= 2 ? UmbilicKind::Lemon : UmbilicKind::Monstar;
  } else if (std::abs(index + 0.5) < 0.1) {
    u.index = -0.5;
    u.kind = UmbilicKind::Star;
  } else {
    u.index = 0;
    u.kind = UmbilicKind::Degenerate;
    u.ridges = 0;
    return u;
  }
  u.ridges = delta > 0 ? 3 : 1;
  return u;
}

}  // namespace ridges
