#include "ridges/readers/mesh_files.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <array>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "ridges/error.hpp"
#include "ridges/readers/file_type.hpp"

namespace ridges {

namespace {

// assimp's PLY reader loops forever on a header cut short and on an ASCII body with stray bytes:
// both are refused here first. The header must end within 64 KiB; an ASCII body must be numbers.
void check_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open");
  std::string line, format;
  int header_lines = 0;
  std::size_t header_bytes = 0;
  bool ended = false;
  while (std::getline(in, line)) {
    header_bytes += line.size() + 1;
    if (header_bytes > 65536) break;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (++header_lines == 1 && line != "ply")
      throw Error(path + ": not a PLY file (no 'ply' line)");
    if (line.rfind("format ", 0) == 0) format = line.substr(7);
    if (line == "end_header") {
      ended = true;
      break;
    }
  }
  if (!ended) throw Error(path + ": the PLY header does not end (no 'end_header'): truncated?");
  if (format.rfind("ascii", 0) != 0) return;
  for (int number = header_lines + 1; std::getline(in, line); ++number) {
    std::istringstream words(line);
    std::string word;
    while (words >> word) {
      char* end = nullptr;
      std::strtod(word.c_str(), &end);
      if (end != word.c_str() + word.size())
        throw Error(path + ":" + std::to_string(number) + ": '" + word +
                    "' is not a number in the PLY body");
    }
  }
}

}  // namespace

TriangleMesh read_mesh_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  if (file_extension(path) == ".ply") check_ply(path);
  Assimp::Importer importer;
  // Not post-processed: assimp's post-processing steps (and its validation step, which also
  // refuses vertex-only point clouds) abort or crash on the inconsistent data of truncated
  // files. The loader's output is checked here; welding and triangulation are done below.
  const aiScene* scene = importer.ReadFile(path, 0);
  if (!scene) throw Error(path + ": cannot read mesh (" + importer.GetErrorString() + ")");
  const std::string broken = path + ": the mesh data is inconsistent (truncated file?)";
  if (scene->mNumMeshes > 0 && !scene->mMeshes) throw Error(broken);
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* m = scene->mMeshes[mi];
    if (!m || (m->mNumVertices > 0 && !m->mVertices) || (m->mNumFaces > 0 && !m->mFaces))
      throw Error(broken);
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices > 0 && !face.mIndices) throw Error(broken);
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= m->mNumVertices)
          throw Error(path + ": a face refers to a missing vertex (truncated file?)");
    }
  }
  // Readers split a vertex wherever its normal or texture coordinate differs (UV seams, hard
  // edges), and files may hold several meshes: vertices at the same position are welded, or a
  // closed surface would read as open and lose its inside.
  TriangleMesh mesh;
  std::map<std::array<float, 3>, std::int32_t> index_of;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* m = scene->mMeshes[mi];
    std::vector<std::int32_t> welded(m->mNumVertices);
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const std::array<float, 3> p{m->mVertices[v].x, m->mVertices[v].y, m->mVertices[v].z};
      const auto [it, added] = index_of.emplace(p, static_cast<std::int32_t>(mesh.xyz.size() / 3));
      if (added) mesh.xyz.insert(mesh.xyz.end(), p.begin(), p.end());
      welded[v] = it->second;
    }
    // Polygons as fans (points and lines are skipped).
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      for (unsigned k = 2; k < face.mNumIndices; ++k)
        for (unsigned corner : {0u, k - 1, k}) mesh.faces.push_back(welded[face.mIndices[corner]]);
    }
  }
  return mesh;
}

std::vector<Vec3> read_xyz_text(const std::string& path, int max_columns) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open");
  std::vector<Vec3> points;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank or comment
    // Every other line is a point: one that does not parse is an error, never skipped, so
    // results line up with the file's lines.
    std::istringstream words(line);
    std::vector<double> values;
    std::string word;
    bool numbers = true;
    while (words >> word) {
      char* end = nullptr;
      const double v = std::strtod(word.c_str(), &end);
      numbers &= end == word.c_str() + word.size() && std::isfinite(v);
      values.push_back(v);
    }
    if (!numbers || values.size() < 3 || static_cast<int>(values.size()) > max_columns)
      throw Error(path + ":" + std::to_string(number) + ": expected " +
                  (max_columns == 3 ? "three finite numbers 'x y z'"
                                    : "finite numbers 'x y z [nx ny nz]'"));
    points.push_back({values[0], values[1], values[2]});
  }
  return points;
}

std::vector<Vec3> read_point_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  if (file_type(path) == FileType::Points) return read_xyz_text(path, 6);
  std::vector<Vec3> points;
  const TriangleMesh m = read_mesh_file(path);
  for (std::size_t i = 0; i + 2 < m.xyz.size(); i += 3)
    points.push_back({m.xyz[i], m.xyz[i + 1], m.xyz[i + 2]});
  return points;
}

}  // namespace ridges
