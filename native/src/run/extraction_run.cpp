#include "ridges/run/extraction_run.hpp"

#include <algorithm>

#include "ridges/error.hpp"
#include "ridges/extract/cancel.hpp"
#include "ridges/extract/extract_ridges.hpp"
#include "ridges/extract/world_transform.hpp"

namespace ridges {

namespace {

const char* curvatures_name(const ExtractionOptions& e) {
  if (e.max_ridges && e.min_ridges) return "both";
  return e.max_ridges ? "max" : "min";
}

Json describe_source(const LoadedSource& source, const SourceSpec& spec) {
  Json src{{"kind", source.kind},
           {"iso", source.surface.iso},
           {"interior", source.surface.interior == Interior::Above ? "above" : "below"}};
  if (!spec.path.empty()) src["path"] = spec.path;
  if (!spec.grid.empty()) src["grid"] = spec.grid;
  if (!spec.polynomial.empty()) {
    src["polynomial"] = spec.polynomial;
    const Box& b = *spec.box;
    src["box"] = {b.lo.x, b.hi.x, b.lo.y, b.hi.y, b.lo.z, b.hi.z};
  }
  const Box d = source.surface.field->domain();
  src["domain"] = {d.lo.x, d.hi.x, d.lo.y, d.hi.y, d.lo.z, d.hi.z};
  return src;
}

}  // namespace

double surface_mesh_spacing(const BSplineField& f) {
  double spacing = f.domain().diagonal() / 128;
  for (int a = 0; a < 3; ++a)
    spacing = std::min(spacing, (f.knots(a).hi() - f.knots(a).lo()) / f.knots(a).num_cells());
  return spacing;
}

RunResult run_extraction(const RunRequest& request) {
  ExtractionOptions options = request.options;
  auto report = [&](const char* stage, double fraction) {
    if (options.progress) options.progress(stage, fraction);
  };
  // Loading and meshing take a share of the progress bar; extraction takes the rest.
  const double load_share = 0.1, mesh_share = request.surface_mesh ? 0.1 : 0.0;
  report("loading", 0);
  check_cancel(options.cancel);
  const LoadedSource source =
      request.mesh ? mesh_to_surface(*request.mesh, request.spec) : load_source(request.spec);
  check_cancel(options.cancel);
  options.flat_curvature = request.flat_curvature.value_or(source.flat_curvature);
  if (request.options.progress) {
    const auto outer = request.options.progress;
    options.progress = [outer, load_share, mesh_share](const char* stage, double fraction) {
      outer(stage, load_share + (1 - load_share - mesh_share) * fraction);
    };
  }
  RunResult run;
  run.result = extract_ridges(source.surface, options);
  to_world(run.result, source.world_from_field);
  run.notices = source.notices;
  run.notices.insert(run.notices.end(), run.result.stats.notes.begin(),
                     run.result.stats.notes.end());
  if (request.surface_mesh) {
    report("surface mesh", 1 - mesh_share);
    SurfaceMesh mesh = isosurface_mesh(source.surface, surface_mesh_spacing(*source.surface.field));
    for (Vec3& v : mesh.vertices) v = source.world_from_field.apply(v);
    run.surface = std::move(mesh);
  }
  run.source = describe_source(source, request.spec);
  const ExtractionOptions& e = options;
  run.parameters = Json{{"curvatures", curvatures_name(e)},
                        {"tolerance", e.tolerance},
                        {"max_step", e.max_step},
                        {"max_turn", e.max_turn},
                        {"seed_spacing", e.seed_spacing},
                        {"min_length", e.min_length},
                        {"min_strength", e.min_strength},
                        {"flat_curvature", e.flat_curvature},
                        {"threads", run.result.stats.threads}};
  report("done", 1);
  return run;
}

Json run_result_json(const RunResult& run) {
  return result_to_json(run.result, run.source, run.parameters);
}

}  // namespace ridges
