#include "ridges/run/extraction_run.hpp"
#include "ridges/readers/vdb_module.hpp"

#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>

#include "ridges/error.hpp"
#include "ridges/extract/extract_ridges.hpp"
#include "ridges/extract/input_proximity.hpp"
#include "ridges/extract/surface_extent.hpp"
#include "ridges/readers/file_type.hpp"
#include "ridges/readers/mesh_source.hpp"
#include "ridges/run/settings.hpp"

namespace ridges {

namespace {

// Sample spacing for the isosurface mesh: the knot spacing (a polynomial's single patch: the
// surface's extent / 128).
double surface_mesh_spacing(const BSplineField& f, const Box& extent) {
  double spacing = automatic_size(f.domain(), extent) / 128;
  for (int a = 0; a < 3; ++a)
    spacing = std::min(spacing, (f.knots(a).hi() - f.knots(a).lo()) / f.knots(a).num_cells());
  return spacing;
}

SourceInfo describe_source(const LoadedSource& source, const SourceSpec& spec) {
  SourceInfo info;
  info.kind = source.kind;
  info.iso = source.surface.iso;
  info.interior = source.surface.interior;
  info.path = spec.path;
  info.grid = spec.grid;
  info.polynomial = spec.polynomial;
  if (!spec.polynomial.empty()) info.box = spec.box;
  return info;
}

}  // namespace

void validate_run_request(const RunRequest& request) {
  validate_source_spec(request.spec);
  ExtractionOptions options = request.options;
  if (request.flat_curvature) options.flat_curvature = *request.flat_curvature;
  validate_extraction_options(options);
  if (request.placement) validate_placement(*request.placement);
}

ExtractionOptions options_for_source(ExtractionOptions base, const LoadedSource& source) {
  base.flat_curvature = source.flat_curvature;
  base.noise = source.noise;
  base.feature_scale = source.feature_scale;
  base.slope_noise = source.slope_noise;
  base.sample_spacing = source.sample_spacing;
  base.input = source.input;
  return base;
}

RunResult run_extraction(const RunRequest& request, const RunControl& control) {
  validate_run_request(request);
  if (request.surface_mesh) require_vdb_module();  // it meshes at the end: fail before the work
  // Loading and meshing take a share of the progress bar; extraction takes the rest.
  // Meshes and point clouds are fitted while loading, which is most of their time (camel: 9 s of
  // 11): they get most of the bar, files that are read as they are a tenth.
  const FileType type = file_type(request.spec.path);
  const bool fitted = request.mesh || type == FileType::Mesh || type == FileType::Points;
  const double load_end = fitted ? 0.7 : 0.1, extract_end = request.surface_mesh ? 0.9 : 1.0;
  const RunControl loading = control.part(0, load_end);
  loading.report("loading", 0);
  loading.check();
  std::optional<Placement> after = request.placement;
  LoadedSource source;
  const auto load_start = std::chrono::steady_clock::now();
  // The thread limit binds the conversions too (OpenVDB's run on TBB).
  std::optional<tbb::global_control> limit;
  if (request.options.threads > 0)
    limit.emplace(tbb::global_control::max_allowed_parallelism, request.options.threads);
  if (request.mesh) {
    source = mesh_to_surface(after ? placed_mesh(*request.mesh, *after) : *request.mesh,
                             request.spec, loading);
    after.reset();  // the vertices were placed
  } else {
    source = load_source(request.spec, loading);
  }
  control.check();
  limit.reset();

  RunResult run;
  run.load_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count();
  run.options = options_for_source(request.options, source);
  if (request.flat_curvature) run.options.flat_curvature = *request.flat_curvature;
  run.result = extract_ridges(source.surface, run.options, control.part(load_end, extract_end));
  if (request.surface_mesh) {
    control.report("surface mesh", extract_end);
    run.surface =
        isosurface_mesh(source.surface, run.result.cells,
                        surface_mesh_spacing(*source.surface.field, run.result.surface_extent));
  }
  run.notices = source.notices;
  if (run.surface && run.options.input)
    if (const long long dropped = drop_pieces_off_input(run.surface->vertices,
                                                        run.surface->triangles, *run.options.input))
      run.notices.push_back("the surface mesh leaves out " + std::to_string(dropped) +
                            " triangles of pieces farther from the input than its fit allows");
  run.notices.insert(run.notices.end(), run.result.stats.notes.begin(),
                     run.result.stats.notes.end());
  if (auto notice = to_world(run.result, run.surface ? &*run.surface : nullptr,
                             source.world_from_field, after))
    run.notices.push_back(*notice);
  run.source = describe_source(source, request.spec);
  run.domain = source.surface.field->domain();
  run.world_from_field = source.world_from_field;
  control.report("done", 1);
  return run;
}

}  // namespace ridges
