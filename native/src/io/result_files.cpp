#include "ridges/io/result_files.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "ridges/error.hpp"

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
    ridges.push_back(std::move(j));
  }
  doc["ridges"] = std::move(ridges);
  Json umbilics = Json::array();
  for (const Umbilic& u : result.umbilics)
    umbilics.push_back({{"position", vec(u.position)},
                        {"index", u.index},
                        {"kind", to_string(u.kind)},
                        {"ridges", u.ridges},
                        {"k", u.k}});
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
      {"zero_gradient_samples", s.zero_gradient_points},
      {"umbilic_like_samples", s.degenerate_samples},
      {"non_generic", s.non_generic},
      {"notes", s.notes}};
  return doc;
}

std::string result_to_vtk(const ExtractionResult& result) {
  std::ostringstream out;
  out.precision(17);
  std::size_t n = 0;
  for (const Ridge& r : result.ridges) n += r.points.size();
  out << "# vtk DataFile Version 3.0\nRidges result\nASCII\nDATASET POLYDATA\n";
  out << "POINTS " << n << " double\n";
  for (const Ridge& r : result.ridges)
    for (const Vec3& p : r.points) out << p.x << ' ' << p.y << ' ' << p.z << '\n';
  out << "LINES " << result.ridges.size() << ' ' << n + result.ridges.size() << '\n';
  std::size_t offset = 0;
  for (const Ridge& r : result.ridges) {
    out << r.points.size();
    for (std::size_t i = 0; i < r.points.size(); ++i) out << ' ' << offset + i;
    out << '\n';
    offset += r.points.size();
  }
  out << "POINT_DATA " << n << '\n';
  auto scalars = [&](const char* name, const char* type, auto&& value) {
    out << "SCALARS " << name << ' ' << type << " 1\nLOOKUP_TABLE default\n";
    for (std::size_t ri = 0; ri < result.ridges.size(); ++ri)
      for (std::size_t i = 0; i < result.ridges[ri].points.size(); ++i) out << value(ri, i) << '\n';
  };
  const auto& R = result.ridges;
  scalars("k1", "double", [&](std::size_t r, std::size_t i) { return R[r].k1[i]; });
  scalars("k2", "double", [&](std::size_t r, std::size_t i) { return R[r].k2[i]; });
  scalars("residual", "double", [&](std::size_t r, std::size_t i) { return R[r].residual[i]; });
  // 0 crest, 1 elliptic, 2 hyperbolic; curvature 0 max, 1 min.
  scalars("class", "int",
          [&](std::size_t r, std::size_t i) { return static_cast<int>(R[r].point_class[i]); });
  scalars("curvature", "int",
          [&](std::size_t r, std::size_t) { return R[r].curvature == Curvature::Max ? 0 : 1; });
  scalars("ridge", "int", [&](std::size_t r, std::size_t) { return static_cast<int>(r); });
  return out.str();
}

std::string result_to_obj(const ExtractionResult& result) {
  std::ostringstream out;
  out.precision(17);
  out << "# Ridges result: one polyline (l) per ridge; 'g' names its curvature\n";
  for (const Ridge& r : result.ridges)
    for (const Vec3& p : r.points) out << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
  std::size_t offset = 1;
  for (std::size_t ri = 0; ri < result.ridges.size(); ++ri) {
    const Ridge& r = result.ridges[ri];
    out << "g ridge_" << ri << '_' << to_string(r.curvature) << "\nl";
    for (std::size_t i = 0; i < r.points.size(); ++i) out << ' ' << offset + i;
    out << '\n';
    offset += r.points.size();
  }
  return out.str();
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error(path + ": cannot open for writing");
  out << text;
  out.close();
  if (!out) throw Error(path + ": write failed");
}

void check_writable(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (fs::is_directory(p)) throw Error(path + ": is a directory");
  if (fs::exists(p)) {
    if (access(path.c_str(), W_OK) != 0) throw Error(path + ": cannot be written");
    return;
  }
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) throw Error(path + ": folder " + dir.string() + " does not exist");
  if (access(dir.c_str(), W_OK) != 0) throw Error(path + ": folder is not writable");
}

}  // namespace ridges
