#include "ridges/extract/ridge_tracer.hpp"

#include <algorithm>
#include <cmath>

#include "ridges/run_control.hpp"

namespace ridges {

UmbilicSet::UmbilicSet(const std::vector<Umbilic>& umbilics, double radius)
    : umbilics_(umbilics), grid_(radius) {
  for (std::size_t i = 0; i < umbilics.size(); ++i)
    grid_.add(umbilics[i].position, static_cast<int>(i));
}

Vec3 predict_on_surface(const MongeJet& m, Vec3 p, Vec3 T, double geodesic_curvature, double h) {
  const double c1 = dot(T, m.t1), c2 = dot(T, m.t2);
  const double normal_curvature = m.k1 * c1 * c1 + m.k2 * c2 * c2;
  const Vec3 bend = normal_curvature * m.normal + geodesic_curvature * cross(m.normal, T);
  return p + h * T + (0.5 * h * h) * bend;
}

double geodesic_turning(Vec3 a, Vec3 b, Vec3 n, double length) {
  return length > 0 ? std::atan2(dot(cross(a, b), n), dot(a, b)) / length : 0.0;
}

RidgeTracer::RidgeTracer(const Surface& s, const TraceSettings& settings,
                         const UmbilicSet& umbilics, const SegmentIndex& traced,
                         const RunControl& control)
    : s_(s),
      o_(settings),
      umbilics_(umbilics),
      traced_(traced),
      control_(control),
      domain_(s.field->domain()) {}

std::optional<RidgeJet> RidgeTracer::correct(Vec3 start, Vec3 orient) const {
  // Newton on the two equations f = iso and phi = 0 at once: grad f is normal and grad_S phi
  // tangent, so the least-norm step is the sum of the two one-dimensional Newton steps. One
  // evaluation of the jet per iteration; phi off the surface is that of the level set through
  // the point, which agrees with the surface's to first order.
  const double goal = 1e-3 * o_.tolerance * o_.diagonal;
  Vec3 q = start;
  double last = INFINITY;
  for (int it = 0; it < 16; ++it) {
    if (!domain_.contains(q)) return std::nullopt;
    const FieldJet jet = s_.field->evaluate(q, 4);
    MongeJet m;
    if (!compute_monge_jet(jet, s_.interior, m)) return std::nullopt;
    RidgeJet r = ridge_jet(m, q, o_.curvature, &orient);
    const double off_surface = std::abs(jet.value() - s_.iso) / m.gradient_norm;
    const double off_ridge = r.distance_estimate();
    const double worst = std::max(off_surface, off_ridge);
    // On the surface to rounding (curvatures are evaluated there), on the ridge to well within
    // the tolerance.
    if (off_surface <= 1e-12 * o_.diagonal && off_ridge <= goal) return r;
    // Stalled by rounding: accept if on the surface and within tolerance of the ridge.
    if (worst >= last && off_ridge <= o_.tolerance * o_.diagonal &&
        off_surface <= 1e-11 * o_.diagonal)
      return r;
    if (!std::isfinite(off_ridge) || off_ridge > 2 * o_.max_step) return std::nullopt;
    last = worst;
    const Vec3 g = jet.gradient();
    const double gphi = dot(r.grad_phi, r.grad_phi);
    q = q - ((jet.value() - s_.iso) / (m.gradient_norm * m.gradient_norm)) * g -
        (r.phi / gphi) * r.grad_phi;
    orient = r.t;
    if (norm(q - start) > 3 * o_.max_step) return std::nullopt;
  }
  return std::nullopt;
}

Vec3 RidgeTracer::tangent(const RidgeJet& r, Vec3 previous) const {
  Vec3 t = cross(r.m.normal, r.grad_phi);
  const double len = norm(t);
  if (!(len > 0)) return {};
  t = (1.0 / len) * t;
  return dot(t, previous) < 0 ? -t : t;
}

namespace {
// A trace's own segments are indexed in groups of this many points; it may run into its own
// earlier part from this group on (the current and previous groups never count).
constexpr std::size_t kOwnGroupPoints = 8;
constexpr std::size_t kOwnFirstGroup = 3;

double angle_between(Vec3 a, Vec3 b) {
  return std::atan2(norm(cross(a, b)), dot(a, b));
}
}  // namespace

RidgeTracer::Half RidgeTracer::trace_half(const RidgeJet& start, Vec3 direction, bool may_close,
                                          const Umbilic* from) const {
  Half half;
  RidgeJet cur = start;
  Vec3 heading = direction;
  double h = 0.25 * o_.max_step;
  double travelled = 0;
  const double scale_floor = 1.0 / o_.diagonal;
  SegmentIndex own(o_.max_step);
  double geodesic = 0;  // the ridge's, over the last step (unknown at the start)
  for (;;) {
    control_.check();
    if (static_cast<int>(half.points.size()) >= o_.max_points) {
      half.end = EndReason::Limit;
      return half;
    }
    const Vec3 T = tangent(cur, heading);
    if (norm(T) == 0) {
      half.end = EndReason::Degenerate;
      return half;
    }
    bool accepted = false, hit_boundary = false;
    RidgeJet next;
    Vec3 next_tangent;
    double turn = 0;
    while (h >= o_.min_step) {
      const Vec3 guess = predict_on_surface(cur.m, cur.position, T, geodesic, h);
      if (!domain_.contains(guess)) {
        hit_boundary = true;
        h *= 0.5;
        continue;
      }
      std::optional<RidgeJet> r = correct(guess, cur.t);
      if (!r) {
        h *= 0.5;
        continue;
      }
      const double step = norm(r->position - cur.position);
      next_tangent = tangent(*r, T);
      turn = angle_between(T, next_tangent);
      if (step > 2 * h || step < 0.3 * h || norm(next_tangent) == 0 ||
          (turn > o_.max_turn && h > 2 * o_.min_step)) {
        h *= 0.5;
        continue;
      }
      next = *r;
      accepted = true;
      break;
    }
    if (!accepted) {
      half.end = hit_boundary ? EndReason::Boundary : EndReason::Degenerate;
      return half;
    }
    const double step_length = norm(next.position - cur.position);
    travelled += step_length;
    geodesic = geodesic_turning(T, next_tangent, cur.m.normal, step_length);

    // An umbilic ahead ends the ridge there: one that the ridge heads into (its tangent line
    // passes close by), not one it merely passes.
    // Of several, the first in the list (umbilics live in one vector), as a scan would find.
    const Umbilic* reached = nullptr;
    umbilics_.for_each_within(next.position, o_.umbilic_radius, [&](const Umbilic& u) {
      if ((reached && reached < &u) || (&u == from && travelled < 2 * o_.umbilic_radius)) return;
      const Vec3 to_u = u.position - next.position;
      const double d = norm(to_u);
      const double along = dot(to_u, next_tangent);
      const double miss = norm(to_u - along * next_tangent);
      if ((along > 0 && miss < 0.5 * o_.umbilic_radius) || d < 0.3 * o_.umbilic_radius)
        reached = &u;
    });
    if (reached) {
      RidgeJet at = next;
      at.position = reached->position;
      at.k = at.k_other = reached->k;
      at.phi = 0;
      half.points.push_back(at);
      half.end = EndReason::Umbilic;
      half.umbilic = reached;
      return half;
    }
    // k1 = k2 away from any known umbilic: the ridge is not defined here.
    const double scale = std::abs(next.k) + std::abs(next.k_other) + scale_floor;
    if (std::abs(next.separation()) < 1e-6 * scale ||
        std::max(std::abs(next.k), std::abs(next.k_other)) < o_.flat_curvature) {
      half.end = EndReason::Degenerate;
      return half;
    }
    // Back at the start: a closed ridge. Also when the step ends just short of the start, within
    // the junction radius, once the own-junction test below would see the start (from the third
    // group of points on): it would end the trace there, and the backward half would trace the
    // whole loop again (the tangle had a loop of twice its length).
    if (may_close && half.points.size() >= 3) {
      const bool passes =
          point_segment_distance(start.position, cur.position, next.position) < 0.25 * h;
      const bool reaches = half.points.size() / kOwnGroupPoints >= kOwnFirstGroup &&
                           norm(next.position - start.position) < o_.junction_radius;
      if (passes || reaches) {
        if (!passes) half.points.push_back(next);
        half.points.push_back(start);
        half.closed = true;
        half.end = EndReason::Closed;
        return half;
      }
    }
    half.points.push_back(next);
    if (traced_.distance(next.position, o_.junction_radius) < o_.junction_radius) {
      half.end = EndReason::Junction;
      return half;
    }
    // Running into its own earlier part (a ridge wandering where directions are ill-defined).
    const int group = static_cast<int>(half.points.size() / kOwnGroupPoints);
    if (group >= static_cast<int>(kOwnFirstGroup) &&
        own.distance(next.position, o_.junction_radius, group - 1) < o_.junction_radius) {
      half.end = EndReason::Junction;
      return half;
    }
    own.add_polyline({cur.position, next.position}, group);
    cur = next;
    heading = next_tangent;
    if (turn < o_.max_turn / 3) h = std::min(1.5 * h, o_.max_step);
  }
}

Ridge RidgeTracer::trace(const RidgeJet& seed, Vec3 direction, const Umbilic* from) const {
  std::vector<RidgeJet> jets;
  Ridge ridge;
  ridge.curvature = o_.curvature;
  const Vec3 T0 = tangent(seed, direction);
  const Vec3 start_direction = norm(T0) > 0 ? T0 : direction;
  Half forward = trace_half(seed, start_direction, from == nullptr, from);
  if (from) {
    RidgeJet at = seed;
    at.position = from->position;
    at.k = at.k_other = from->k;
    at.phi = 0;
    jets.push_back(at);
    jets.push_back(seed);
    jets.insert(jets.end(), forward.points.begin(), forward.points.end());
    ridge.ends[0] = EndReason::Umbilic;
    ridge.ends[1] = forward.end;
  } else if (forward.closed) {
    jets.push_back(seed);
    jets.insert(jets.end(), forward.points.begin(), forward.points.end());
    ridge.closed = true;
    ridge.ends[0] = ridge.ends[1] = EndReason::Closed;
  } else {
    Half backward = trace_half(seed, -start_direction, false, nullptr);
    jets.assign(backward.points.rbegin(), backward.points.rend());
    jets.push_back(seed);
    jets.insert(jets.end(), forward.points.begin(), forward.points.end());
    ridge.ends[0] = backward.end;
    ridge.ends[1] = forward.end;
  }
  for (const RidgeJet& j : jets) {
    ridge.points.push_back(j.position);
    const bool max = o_.curvature == Curvature::Max;
    ridge.k1.push_back(max ? j.k : j.k_other);
    ridge.k2.push_back(max ? j.k_other : j.k);
    ridge.P.push_back(j.P);
    const bool at_umbilic = j.k == j.k_other;
    ridge.residual.push_back(at_umbilic ? 0.0 : j.distance_estimate() / o_.diagonal);
    ridge.phi_slope.push_back(at_umbilic ? 0.0 : norm(j.grad_phi));
  }
  return ridge;
}

}  // namespace ridges
