#include "extract_command.hpp"

#include <algorithm>
#include <iostream>
#include <memory>
#include <utility>

#include "ridges/error.hpp"
#include "ridges/output/result_files.hpp"
#include "ridges/output/result_json.hpp"
#include "ridges/run/extraction_run.hpp"
#include "source_options.hpp"

namespace ridges::cli {

namespace {

// What the CLI hides by default: ridges within about 1.2 sigma of the noise (confidence.hpp).
constexpr double kDefaultMinConfidence = 0.5;

struct ExtractCommandOptions {
  SourceOptions source;
  ExtractionOptions extraction;
  std::string curvatures = "both";
  std::string json_path, vtk_path, obj_path, surface_mesh_path;
  CLI::Option* flat_option = nullptr;
};

void run_extract(ExtractCommandOptions& o) {
  // Every output path is checked before the work starts.
  if (o.json_path.empty() && o.vtk_path.empty() && o.obj_path.empty())
    throw Error("no output: give -o FILE.json, --vtk FILE or --obj FILE");
  // '-' (standard output) is for the JSON only; two outputs may not share a file.
  const std::pair<const char*, const std::string*> outputs[] = {
      {"-o", &o.json_path},
      {"--vtk", &o.vtk_path},
      {"--obj", &o.obj_path},
      {"--surface-mesh", &o.surface_mesh_path}};
  for (std::size_t i = 0; i < std::size(outputs); ++i) {
    const auto& [option, path] = outputs[i];
    if (path->empty()) continue;
    if (*path == "-") {
      if (i != 0) throw Error(std::string(option) + " -: only -o writes to standard output");
      continue;
    }
    for (std::size_t j = 0; j < i; ++j)
      if (*outputs[j].second == *path)
        throw Error(std::string(outputs[j].first) + " and " + option + " name the same file " +
                    *path);
    check_writable(*path);
  }
  RunRequest request;
  request.spec = o.source.spec();
  request.options = o.extraction;
  request.options.max_ridges = o.curvatures != "min";
  request.options.min_ridges = o.curvatures != "max";
  if (o.flat_option->count() > 0) request.flat_curvature = o.extraction.flat_curvature;
  request.surface_mesh = !o.surface_mesh_path.empty();
  const RunResult run = run_extraction(request);
  const ExtractionResult& result = run.result;
  if (!o.json_path.empty()) {
    const std::string text = run_result_json(run).dump(1) + "\n";
    if (o.json_path == "-")
      std::cout << text;
    else
      write_text_file(o.json_path, text);
  }
  if (!o.vtk_path.empty()) write_text_file(o.vtk_path, result_to_vtk(result));
  if (!o.obj_path.empty()) write_text_file(o.obj_path, result_to_obj(result));
  if (run.surface) write_ply(*run.surface, o.surface_mesh_path);
  std::size_t points = 0;
  for (const Ridge& r : result.ridges) points += r.points.size();
  std::cerr << "ridges: " << result.ridges.size() << " ridges (" << points << " points), "
            << result.umbilics.size() << " umbilics in " << result.stats.seconds << " s (and "
            << run.load_seconds << " s reading the source and making its field)\n";
  // What the confidence filter dropped, so an empty or thin result is not a silent one.
  const ExtractionStats& st = result.stats;
  if (st.ridges_below_confidence > 0 || st.umbilics_below_confidence > 0)
    std::cerr << "ridges: " << st.ridges_below_confidence << " ridges and "
              << st.umbilics_below_confidence << " umbilics below --min-confidence "
              << request.options.min_confidence << " are not in the output (0 keeps them)\n";
  for (const std::string& note : run.notices) std::cerr << "ridges: note: " << note << '\n';
}

}  // namespace

void add_extract_command(CLI::App& app) {
  auto o = std::make_shared<ExtractCommandOptions>();
  CLI::App* cmd = app.add_subcommand("extract", "Extract the ridges of the surface");
  o->source.add_to(*cmd);
  cmd->add_option("-o,--output", o->json_path, "Result JSON file ('-' for stdout)");
  cmd->add_option("--vtk", o->vtk_path, "Also write legacy VTK polydata (ParaView)");
  cmd->add_option("--obj", o->obj_path, "Also write OBJ polylines");
  cmd->add_option("--surface-mesh", o->surface_mesh_path,
                  "Also write the isosurface the ridges lie on as a PLY triangle mesh");
  cmd->add_option("--curvatures", o->curvatures, "Which ridges: max, min or both")
      ->check(CLI::IsMember({"max", "min", "both"}))
      ->capture_default_str();
  ExtractionOptions& e = o->extraction;
  cmd->add_option("--tolerance", e.tolerance, "Residual tolerance (distance / domain diagonal)")
      ->capture_default_str();
  cmd->add_option(
         "--max-step", e.max_step,
         "Largest step, fraction of the domain diagonal (0: auto, from the surface's size)")
      ->capture_default_str();
  cmd->add_option("--max-turn", e.max_turn, "Largest turning per step, radians")
      ->capture_default_str();
  cmd->add_option("--seed-spacing", e.seed_spacing,
                  "Seed sampling spacing, fraction of the domain diagonal (0: auto, from the "
                  "surface's size)")
      ->capture_default_str();
  cmd->add_option("--min-length", e.min_length,
                  "Drop ridges shorter than this (fraction of diagonal)")
      ->capture_default_str();
  cmd->add_option("--min-strength", e.min_strength, "Drop ridges weaker than this")
      ->capture_default_str();
  e.min_confidence = kDefaultMinConfidence;
  cmd->add_option("--min-confidence", e.min_confidence,
                  "Drop ridges and umbilics whose confidence (0..1: how far they stand out of "
                  "the sampling's noise at the feature scale) is below this; 0 keeps everything")
      ->capture_default_str();
  o->flat_option = cmd->add_option(
      "--flat-curvature", e.flat_curvature,
      "Ignore flat parts: |k1|, |k2| below this times 1/diagonal (default: 0.5 for meshes and "
      "point clouds, 0 otherwise)");
  cmd->add_option("--threads", e.threads, "Worker threads (0: all cores)")->capture_default_str();
  cmd->callback([o] { run_extract(*o); });
}

}  // namespace ridges::cli
