#include "ridges/run/probe.hpp"

#include "ridges/error.hpp"
#include "ridges/run/placement.hpp"
#include "ridges/surface/surface_projection.hpp"

namespace ridges {

std::vector<ProbeSample> probe_points(const LoadedSource& source, const std::vector<Vec3>& points) {
  const RigidMotion& w = source.world_from_field;
  std::vector<ProbeSample> out;
  out.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ProjectionResult r = try_project_to_surface(source.surface, to_field(w, points[i]));
    if (!r.point) throw Error("point " + std::to_string(i + 1) + ": " + r.failure);
    ProbeSample s;
    s.jet = monge_jet_at(source.surface, *r.point);
    s.position = w.apply(*r.point);
    s.normal = w.rotate(s.jet.normal);
    s.t1 = w.rotate(s.jet.t1);
    s.t2 = w.rotate(s.jet.t2);
    out.push_back(s);
  }
  return out;
}

}  // namespace ridges
