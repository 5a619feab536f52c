#include "ridges/readers/mesh_files.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <array>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "memory_guard.hpp"
#include "ridges/error.hpp"
#include "ridges/readers/file_type.hpp"

namespace ridges {

namespace {

// assimp's readers trust the counts in a file's header: a PLY header cut short or an ASCII body
// with stray bytes makes its PLY reader loop forever, and a count of 10^15 faces makes it
// allocate gigabytes. PLY headers are checked here first, OFF is read here entirely; counts
// are checked against what the file's size can hold (each record takes at least a few bytes).
std::uintmax_t body_bytes(const std::string& path, std::uintmax_t header_bytes) {
  const std::uintmax_t size = std::filesystem::file_size(path);
  return size > header_bytes ? size - header_bytes : 0;
}

// The whole of `word` as a number (strtod's syntax, so "inf" and "nan" are numbers too).
std::optional<double> number_token(const std::string& word) {
  char* end = nullptr;
  const double v = std::strtod(word.c_str(), &end);
  if (word.empty() || end != word.c_str() + word.size()) return std::nullopt;
  return v;
}

[[noreturn]] void too_many(const std::string& path, const std::string& what, double count,
                           std::uintmax_t bytes) {
  throw Error(path + ": the header counts " + count_text(count) + " " + what + ", more than its " +
              std::to_string(bytes) + " bytes of data can hold (truncated or corrupt file?)");
}

std::size_t ply_type_size(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "double" || type == "float64") return 8;
  return 4;  // int, uint, float and their sized names
}

void check_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open");
  std::string line, format;
  int header_lines = 0;
  std::uintmax_t header_bytes = 0;
  bool ended = false;
  // Per element: its count and the least bytes one record takes (ASCII: 2 per value).
  std::vector<std::pair<double, double>> elements;
  while (std::getline(in, line)) {
    header_bytes += line.size() + 1;
    if (header_bytes > 65536) break;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (++header_lines == 1 && line != "ply")
      throw Error(path + ": not a PLY file (no 'ply' line)");
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "format") {
      words >> format;
    } else if (keyword == "element") {
      std::string name;
      double count = -1;
      words >> name >> count;
      if (!(count >= 0)) throw Error(path + ": bad PLY element line '" + line + "'");
      elements.push_back({count, 0});
    } else if (keyword == "property" && !elements.empty()) {
      std::string type;
      words >> type;
      if (type == "list") words >> type;  // a list takes at least its count
      elements.back().second += format == "ascii" ? 2 : ply_type_size(type);
    } else if (line == "end_header") {
      ended = true;
      break;
    }
  }
  if (!ended) throw Error(path + ": the PLY header does not end (no 'end_header'): truncated?");
  const std::uintmax_t body = body_bytes(path, header_bytes);
  double needed = 0;
  for (const auto& [count, bytes] : elements) needed += count * bytes;
  if (needed > static_cast<double>(body)) too_many(path, "PLY records", needed, body);
  if (format != "ascii") return;
  for (int number = header_lines + 1; std::getline(in, line); ++number) {
    std::istringstream words(line);
    std::string word;
    while (words >> word) {
      const std::optional<double> v = number_token(word);
      if (!v || !std::isfinite(*v))  // assimp would read "nan" as some other number
        throw Error(path + ":" + std::to_string(number) + ": '" + word + "' is not a " +
                    (v ? "finite " : "") + "number in the PLY body");
    }
  }
}

// assimp's text parsers read "nan" and "inf" as other numbers (a tetrahedron with the vertex
// 'v 0 nan 0' became one with two vertices at the origin, silently), so the vertex lines of
// OBJ and ASCII STL files are checked here first: every coordinate a finite number.
void check_text_vertices(const std::string& path, bool stl) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open");
  if (stl) {
    // A binary STL (which may start with "solid" too) is 84 bytes plus 50 per triangle.
    char head[84] = {};
    in.read(head, sizeof head);
    std::uint32_t count = 0;
    std::memcpy(&count, head + 80, sizeof count);
    if (in.gcount() < 5 || std::string(head, 5) != "solid" ||
        std::filesystem::file_size(path) == 84 + 50 * std::uintmax_t{count})
      return;
    in.seekg(0);
  }
  const std::string key = stl ? "vertex" : "v";
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (auto hash = line.find('#'); !stl && hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string word;
    if (!(words >> word) || word != key) continue;
    while (words >> word) {
      const std::optional<double> v = number_token(word);
      if (!v || !std::isfinite(*v))
        throw Error(path + ":" + std::to_string(number) + ": a vertex coordinate is not a " +
                    "finite number: '" + word + "'");
    }
  }
}

// Vertices at the same position become one (readers split them at UV seams and hard edges, and
// files repeat them): otherwise a closed surface would read as open and lose its inside.
TriangleMesh welded(const TriangleMesh& mesh) {
  TriangleMesh out;
  std::map<std::array<float, 3>, std::int32_t> index_of;
  std::vector<std::int32_t> new_index(mesh.xyz.size() / 3);
  for (std::size_t v = 0; v < new_index.size(); ++v) {
    const std::array<float, 3> p{mesh.xyz[3 * v], mesh.xyz[3 * v + 1], mesh.xyz[3 * v + 2]};
    const auto [it, added] = index_of.emplace(p, static_cast<std::int32_t>(out.xyz.size() / 3));
    if (added) out.xyz.insert(out.xyz.end(), p.begin(), p.end());
    new_index[v] = it->second;
  }
  out.faces.reserve(mesh.faces.size());
  for (std::int32_t i : mesh.faces) out.faces.push_back(new_index[static_cast<std::size_t>(i)]);
  return out;
}

// OFF is read here, not by assimp, whose OFF loader crashes on malformed counts (found by
// fuzzing): "[ST][C][N][4]OFF" (counts may follow on the same line), '#' comments, then
// "vertices faces [edges]", vertex lines "x y z ..." and face lines "n i1 .. in ...".
class OffTokens {
 public:
  explicit OffTokens(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw Error(path + ": cannot open");
  }
  // The next token, from the next non-empty line when the current one is used up.
  bool next(std::string& word) {
    while (!(words_ >> word)) {
      std::string line;
      if (!std::getline(in_, line)) return false;
      ++line_;
      if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
      words_.clear();
      words_.str(line);
    }
    return true;
  }
  double number(const char* what) {
    std::string word;
    if (!next(word)) fail(std::string("the file ends before ") + what);
    const std::optional<double> v = number_token(word);
    if (!v || !std::isfinite(*v)) fail(std::string("expected ") + what + ", found '" + word + "'");
    return *v;
  }
  // Skips what is left of the current line (colours, texture coordinates).
  void end_line() {
    words_.clear();
    words_.str("");
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(path_ + ":" + std::to_string(line_) + ": " + what);
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::istringstream words_;
  int line_ = 0;
};

TriangleMesh read_off(const std::string& path) {
  OffTokens t(path);
  std::string keyword;
  if (!t.next(keyword) || keyword.size() < 3 || keyword.compare(keyword.size() - 3, 3, "OFF") != 0)
    t.fail("not an OFF file (no OFF keyword)");
  if (keyword.find('4') != std::string::npos || keyword.find('n') != std::string::npos)
    t.fail("only 3D OFF files are supported");
  const double nv = t.number("the vertex count"), nf = t.number("the face count");
  t.end_line();  // the edge count, if any
  if (nv != std::floor(nv) || nf != std::floor(nf) || nv < 0 || nf < 0)
    t.fail("the counts must be whole numbers");
  // Each vertex line takes at least 6 bytes, each face line 8: counts beyond that are corrupt.
  const double size = static_cast<double>(std::filesystem::file_size(path));
  if (6 * nv + 8 * nf > size)
    too_many(path, "vertices and faces", nv + nf, static_cast<std::uintmax_t>(size));
  std::vector<float> xyz;
  xyz.reserve(static_cast<std::size_t>(3 * nv));
  for (double v = 0; v < nv; ++v) {
    for (int k = 0; k < 3; ++k) xyz.push_back(static_cast<float>(t.number("a coordinate")));
    t.end_line();
  }
  // Vertices in the order the faces use them (as assimp gave them: the distance field's
  // rounding depends a little on the order), unused ones dropped, then welded.
  TriangleMesh mesh;
  std::vector<std::int32_t> corners;
  for (double f = 0; f < nf; ++f) {
    const double n = t.number("a face's vertex count");
    if (n != std::floor(n) || n < 0 || n > 1e6) t.fail("bad vertex count of a face");
    corners.clear();
    for (int k = 0; k < static_cast<int>(n); ++k) {
      const double index = t.number("a vertex index");
      if (index != std::floor(index) || index < 0 || index >= nv)
        t.fail("a face refers to vertex " + count_text(index) + ", but the file has " +
               count_text(nv));
      corners.push_back(static_cast<std::int32_t>(index));
    }
    t.end_line();
    const auto first = static_cast<std::int32_t>(mesh.xyz.size() / 3);
    for (std::int32_t c : corners) mesh.xyz.insert(mesh.xyz.end(), &xyz[3 * c], &xyz[3 * c + 3]);
    for (std::size_t k = 2; k < corners.size(); ++k)
      for (std::size_t c : {std::size_t{0}, k - 1, k})
        mesh.faces.push_back(first + static_cast<std::int32_t>(c));
  }
  return welded(mesh);
}

}  // namespace

TriangleMesh read_mesh_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  if (file_extension(path) == ".ply") check_ply(path);
  if (file_extension(path) == ".off") return read_off(path);
  if (file_extension(path) == ".obj" || file_extension(path) == ".stl")
    check_text_vertices(path, file_extension(path) == ".stl");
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
  // Several meshes become one, then welded (readers split vertices at UV seams and hard edges).
  TriangleMesh mesh;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* m = scene->mMeshes[mi];
    const auto first = static_cast<std::int32_t>(mesh.xyz.size() / 3);
    for (unsigned v = 0; v < m->mNumVertices; ++v)
      mesh.xyz.insert(mesh.xyz.end(), {m->mVertices[v].x, m->mVertices[v].y, m->mVertices[v].z});
    // Polygons as fans (points and lines are skipped).
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      for (unsigned k = 2; k < face.mNumIndices; ++k)
        for (unsigned corner : {0u, k - 1, k})
          mesh.faces.push_back(first + static_cast<std::int32_t>(face.mIndices[corner]));
    }
  }
  return welded(mesh);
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
      const std::optional<double> v = number_token(word);
      numbers &= v && std::isfinite(*v);
      values.push_back(v.value_or(0));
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
  return vertices_of(read_mesh_file(path));
}

std::vector<Vec3> vertices_of(const TriangleMesh& mesh) {
  std::vector<Vec3> points;
  points.reserve(mesh.xyz.size() / 3);
  for (std::size_t i = 0; i + 2 < mesh.xyz.size(); i += 3)
    points.push_back({mesh.xyz[i], mesh.xyz[i + 1], mesh.xyz[i + 2]});
  return points;
}

}  // namespace ridges
