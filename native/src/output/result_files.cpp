#include "ridges/output/result_files.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ridges/error.hpp"

namespace ridges {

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

namespace {

// Written beside the target and renamed over it: a failed write never leaves a truncated file
// where a complete one is expected.
template <typename Write>
void write_atomically(const std::string& path, Write&& write) {
  const std::string temporary = path + ".part";
  {
    std::ofstream out(temporary, std::ios::binary);
    if (!out) throw Error(path + ": cannot open for writing");
    write(out);
    out.close();
    if (!out) {
      std::remove(temporary.c_str());
      throw Error(path + ": write failed (disk full?)");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw Error(path + ": cannot replace it");
  }
}

}  // namespace

void write_text_file(const std::string& path, const std::string& text) {
  write_atomically(path, [&](std::ostream& out) { out << text; });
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

void write_ply(const SurfaceMesh& mesh, const std::string& path) {
  write_atomically(path, [&](std::ostream& out) {
    out.precision(9);
    out << "ply\nformat ascii 1.0\ncomment Ridges: the isosurface the ridges lie on\n"
        << "element vertex " << mesh.vertices.size() << "\nproperty float x\nproperty float y\n"
        << "property float z\nelement face " << mesh.triangles.size()
        << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const Vec3& p : mesh.vertices) out << p.x << ' ' << p.y << ' ' << p.z << '\n';
    for (const auto& t : mesh.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  });
}

}  // namespace ridges
