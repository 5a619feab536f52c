// Mesh and point files in: OBJ, PLY (ascii and binary), OFF, STL through assimp; XYZ text.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ridges/vec3.hpp"

namespace ridges {

struct TriangleMesh {
  std::vector<float> xyz;           // 3 per vertex, world coordinates
  std::vector<std::int32_t> faces;  // 3 per triangle, indices into the vertices
};

// Vertices at the same position are welded (readers split them at UV seams and hard edges).
// Throws ridges::Error.
TriangleMesh read_mesh_file(const std::string& path);
// XYZ text files (x y z [nx ny nz] per line), or the vertices of a PLY.
std::vector<Vec3> read_point_file(const std::string& path);
// A mesh's vertices as points (a PLY without faces is a point cloud).
std::vector<Vec3> vertices_of(const TriangleMesh& mesh);
// One point per line, "x y z" and at most `max_columns` finite numbers in all ('#' starts a
// comment, blank lines are skipped). Any other line is an error naming its number.
std::vector<Vec3> read_xyz_text(const std::string& path, int max_columns);

}  // namespace ridges
