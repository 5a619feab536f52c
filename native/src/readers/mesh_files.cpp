#include "ridges/readers/mesh_files.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <array>
#include <assimp/Importer.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "ridges/error.hpp"
#include "ridges/readers/file_type.hpp"

namespace ridges {

TriangleMesh read_mesh_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene) throw Error(path + ": cannot read mesh (" + importer.GetErrorString() + ")");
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
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      for (int k = 0; k < 3; ++k) mesh.faces.push_back(welded[face.mIndices[k]]);
    }
  }
  return mesh;
}

std::vector<Vec3> read_point_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  std::vector<Vec3> points;
  if (file_type(path) == FileType::Points) {
    std::ifstream in(path);
    if (!in) throw Error(path + ": cannot open");
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
      std::istringstream words(line);
      Vec3 p;
      if (!(words >> p.x)) continue;
      if (!(words >> p.y >> p.z) || !is_finite(p))
        throw Error(path + ":" + std::to_string(number) + ": expected 'x y z [nx ny nz]'");
      points.push_back(p);
    }
    return points;
  }
  const TriangleMesh m = read_mesh_file(path);
  for (std::size_t i = 0; i + 2 < m.xyz.size(); i += 3)
    points.push_back({m.xyz[i], m.xyz[i + 1], m.xyz[i + 2]});
  return points;
}

// Distance fields of triangles and sphere unions have creases at voxel scale (facet edges,
// sphere seams) that the B-spline keeps as curvature noise: hundreds of spurious ridges and

}  // namespace ridges
