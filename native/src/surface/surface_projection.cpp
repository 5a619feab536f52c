#include "ridges/surface/surface_projection.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ridges/error.hpp"

namespace ridges {

namespace {
std::string describe(Vec3 p) {
  std::ostringstream s;
  s << "(" << p.x << ", " << p.y << ", " << p.z << ")";
  return s.str();
}
}  // namespace

ProjectionResult try_project_to_surface(const Surface& surface, Vec3 start,
                                        const ProjectionOptions& options) {
  ProjectionResult result;
  const BSplineField& field = *surface.field;
  const Box domain = field.domain();
  const double diagonal = domain.diagonal();
  if (!is_finite(start)) {
    result.failure = "start point is not finite";
    return result;
  }
  Vec3 x = start;
  for (int a = 0; a < 3; ++a) x[a] = std::clamp(x[a], domain.lo[a], domain.hi[a]);
  const Vec3 origin = x;

  FieldJet jet = field.evaluate(x, 1);
  double residual = jet.value() - surface.iso;
  for (int it = 0; it < options.max_iterations; ++it) {
    result.iterations = it + 1;
    const Vec3 g = jet.gradient();
    const double gg = dot(g, g);
    if (!(gg > 0) || !std::isfinite(gg)) {
      result.failure = "the gradient vanishes at " + describe(x);
      return result;
    }
    const double distance = std::abs(residual) / std::sqrt(gg);
    if (distance <= options.tolerance * diagonal) {
      result.point = x;
      return result;
    }
    // Newton step along the gradient, halved until |f - iso| decreases and x stays in the domain.
    Vec3 step = (-residual / gg) * g;
    const double cap = 0.1 * diagonal;
    if (norm(step) > cap) step = (cap / norm(step)) * step;
    bool improved = false;
    for (int halving = 0; halving < 40; ++halving, step = 0.5 * step) {
      const Vec3 candidate = x + step;
      if (!domain.contains(candidate)) continue;
      const FieldJet cj = field.evaluate(candidate, 1);
      const double cr = cj.value() - surface.iso;
      if (std::abs(cr) < std::abs(residual)) {
        x = candidate;
        jet = cj;
        residual = cr;
        improved = true;
        break;
      }
    }
    if (!improved) {
      // Already as close as rounding allows: accept when within a looser bound.
      if (distance <= 1e3 * options.tolerance * diagonal) {
        result.point = x;
        return result;
      }
      result.failure = "no point of the surface near " + describe(start) + " (Newton stalls at " +
                       describe(x) + ")";
      return result;
    }
    if (norm(x - origin) > options.max_travel * diagonal) {
      result.failure = "no point of the surface near " + describe(start);
      return result;
    }
  }
  result.failure = "projection of " + describe(start) + " did not converge";
  return result;
}

Vec3 project_to_surface(const Surface& surface, Vec3 start, const ProjectionOptions& options) {
  ProjectionResult r = try_project_to_surface(surface, start, options);
  if (!r.point) throw Error(r.failure);
  return *r.point;
}

}  // namespace ridges
