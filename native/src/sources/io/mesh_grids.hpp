// The OpenVDB level sets behind mesh and point-cloud sources, for `ridges convert`.
#pragma once

#include <openvdb/openvdb.h>

#include "ridges/sources/mesh_source.hpp"

namespace ridges {

struct MeshGrid {
  openvdb::FloatGrid::Ptr grid;
  double iso = 0;
  std::vector<std::string> notices;
};

MeshGrid mesh_level_set(const TriangleMesh& mesh, const SourceSpec& spec);
MeshGrid points_level_set(const std::vector<Vec3>& points, const SourceSpec& spec);

}  // namespace ridges
