#include "probe_command.hpp"

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "ridges/error.hpp"
#include "ridges/readers/mesh_files.hpp"
#include "ridges/run/probe.hpp"
#include "ridges/run/settings.hpp"
#include "source_options.hpp"

namespace ridges::cli {

namespace {

struct ProbeOptions {
  SourceOptions source;
  std::string points_path;
};

nlohmann::ordered_json to_json(Vec3 v) {
  return {v.x, v.y, v.z};
}

void run_probe(const ProbeOptions& options) {
  const SourceSpec spec = options.source.spec();
  validate_source_spec(spec);
  const LoadedSource source = load_source(spec);
  const std::vector<Vec3> points = read_xyz_text(options.points_path, 3);
  std::vector<ProbeSample> samples;
  try {
    samples = probe_points(source, points);
  } catch (const Error& e) {
    throw Error(options.points_path + ": " + e.what());
  }
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const ProbeSample& p : samples) {
    const MongeJet& m = p.jet;
    out.push_back({{"position", to_json(p.position)},
                   {"normal", to_json(p.normal)},
                   {"k1", m.k1},
                   {"k2", m.k2},
                   {"t1", to_json(p.t1)},
                   {"t2", to_json(p.t2)},
                   {"phi1", m.phi1},
                   {"phi2", m.phi2},
                   {"P1", m.P1},
                   {"P2", m.P2},
                   {"b", m.b},
                   {"c", m.c}});
  }
  std::cout << out.dump(2) << '\n';
}

}  // namespace

void add_probe_command(CLI::App& app) {
  auto options = std::make_shared<ProbeOptions>();
  CLI::App* probe = app.add_subcommand(
      "probe", "Project points onto the surface and print their curvatures, directions and jets");
  options->source.add_to(*probe);
  probe->add_option("--points", options->points_path, "File with one 'x y z' per line")->required();
  probe->callback([options] { run_probe(*options); });
}

}  // namespace ridges::cli
