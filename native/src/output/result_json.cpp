#include "ridges/output/result_json.hpp"

namespace ridges {

namespace {
Json vec(Vec3 v) {
  return Json::array({v.x, v.y, v.z});
}
}  // namespace

Json result_to_json(const ExtractionResult& result, const Json& source, const Json& parameters) {
  Json doc;
  doc["format"] = "ridges";
  doc["version"] = 1;
  doc["source"] = source;
  doc["parameters"] = parameters;
  Json ridges = Json::array();
  for (const Ridge& r : result.ridges) {
    Json j;
    j["curvature"] = to_string(r.curvature);
    j["closed"] = r.closed;
    Json points = Json::array(), classes = Json::array();
    for (const Vec3& p : r.points) points.push_back(vec(p));
    for (PointClass c : r.point_class) classes.push_back(to_string(c));
    j["points"] = std::move(points);
    j["class"] = std::move(classes);
    j["k1"] = r.k1;
    j["k2"] = r.k2;
    j["residual"] = r.residual;
    j["ends"] = Json::array({to_string(r.ends[0]), to_string(r.ends[1])});
    j["length"] = r.length;
    j["strength"] = r.strength;
    j["sharpness"] = r.sharpness;
    j["confidence"] = r.confidence;
    j["point_confidence"] = r.point_confidence;
    ridges.push_back(std::move(j));
  }
  doc["ridges"] = std::move(ridges);
  Json umbilics = Json::array();
  for (const Umbilic& u : result.umbilics)
    umbilics.push_back({{"position", vec(u.position)},
                        {"index", u.index},
                        {"kind", to_string(u.kind)},
                        {"ridges", u.ridges},
                        {"k", u.k},
                        {"confidence", u.confidence},
                        {"isolation", u.isolation}});
  doc["umbilics"] = std::move(umbilics);
  const ExtractionStats& s = result.stats;
  Json stages = Json::object();
  for (const auto& [name, seconds] : s.stages) stages[name] = seconds;
  Json seeds = Json::object();
  for (const auto& [kind, count] : s.seeds) seeds[kind] = count;
  doc["stats"] = {
      {"seconds", s.seconds},
      {"stages", stages},
      {"threads", s.threads},
      {"cells",
       {{"total", s.cells_total},
        {"retained", s.cells_retained},
        {"retained_fraction", s.cells_total ? double(s.cells_retained) / s.cells_total : 0.0},
        {"seed_sub_cells", s.seed_cells}}},
      {"seeds", seeds},
      {"seeds_dropped", s.seeds_dropped},
      {"surface_samples", s.surface_samples},
      {"zero_gradient_samples", s.zero_gradient_samples},
      {"umbilic_like_samples", s.umbilic_like_samples},
      {"below_confidence",
       {{"ridges", s.ridges_below_confidence},
        {"umbilics", s.umbilics_below_confidence},
        {"seeds", s.seeds_below_confidence}}},
      {"off_input", {{"ridges", s.ridges_off_input}, {"umbilics", s.umbilics_off_input}}},
      {"non_generic", s.non_generic},
      {"notes", s.notes}};
  return doc;
}

namespace {

const char* curvatures_name(const ExtractionOptions& e) {
  if (e.max_ridges && e.min_ridges) return "both";
  return e.max_ridges ? "max" : "min";
}

Json source_json(const RunResult& run) {
  const SourceInfo& s = run.source;
  Json src{{"kind", s.kind},
           {"iso", s.iso},
           {"interior", s.interior == Interior::Above ? "above" : "below"}};
  if (!s.path.empty()) src["path"] = s.path;
  if (!s.grid.empty()) src["grid"] = s.grid;
  if (!s.polynomial.empty()) {
    src["polynomial"] = s.polynomial;
    const Box& b = *s.box;
    src["box"] = {b.lo.x, b.hi.x, b.lo.y, b.hi.y, b.lo.z, b.hi.z};
  }
  const Box& d = run.domain;
  src["domain"] = {d.lo.x, d.hi.x, d.lo.y, d.hi.y, d.lo.z, d.hi.z};
  return src;
}

Json parameters_json(const RunResult& run) {
  const ExtractionOptions& e = run.options;
  return Json{{"curvatures", curvatures_name(e)},
              {"tolerance", e.tolerance},
              {"max_step", e.max_step},
              {"max_turn", e.max_turn},
              {"seed_spacing", e.seed_spacing},
              {"min_length", e.min_length},
              {"min_strength", e.min_strength},
              {"flat_curvature", e.flat_curvature},
              {"feature_scale", e.feature_scale},
              {"slope_noise", e.slope_noise},
              {"sample_spacing", e.sample_spacing},
              {"noise", e.noise},
              {"min_confidence", e.min_confidence},
              {"ending_umbilic_confidence", e.ending_umbilic_confidence},
              {"threads", run.result.stats.threads}};
}

}  // namespace

Json run_result_json(const RunResult& run) {
  Json doc = result_to_json(run.result, source_json(run), parameters_json(run));
  doc["stats"]["load_seconds"] = run.load_seconds;
  return doc;
}

}  // namespace ridges
