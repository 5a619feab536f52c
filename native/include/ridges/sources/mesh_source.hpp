// Meshes and point clouds in: a signed distance field (OpenVDB mesh-to-volume, or particles to a
// level set) sampled at a resolution, whose zero isosurface approximates the input.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ridges/sources/load_source.hpp"

namespace ridges {

struct TriangleMesh {
  std::vector<float> xyz;           // 3 per vertex, world coordinates
  std::vector<std::int32_t> faces;  // 3 per triangle
};

// OBJ, PLY (ascii and binary), OFF, STL through assimp. Throws ridges::Error.
TriangleMesh read_mesh_file(const std::string& path);
// XYZ text files (x y z [nx ny nz] per line), or a PLY with vertices only.
std::vector<Vec3> read_point_file(const std::string& path);

// Closed manifold meshes give a signed level set (interior below, iso 0). Open or non-manifold
// meshes give an unsigned distance with the isovalue offset by one voxel, and a notice.
// Throws for an empty mesh, NaN vertices, bad indices, or a resolution whose memory estimate
// exceeds the machine's.
LoadedSource mesh_to_surface(const TriangleMesh& mesh, const SourceSpec& spec);
LoadedSource points_to_surface(const std::vector<Vec3>& points, const SourceSpec& spec);

}  // namespace ridges
