// The OpenVDB level sets behind mesh and point-cloud sources (for mesh_to_surface and
// `ridges convert`), and the surface source one of them becomes.
#pragma once

#include <openvdb/openvdb.h>

#include "ridges/readers/mesh_source.hpp"
#include "ridges/readers/source_defaults.hpp"

namespace ridges {

struct MeshGrid {
  openvdb::FloatGrid::Ptr grid;
  double iso = 0;
  std::vector<std::string> notices;
};

MeshGrid mesh_level_set(const TriangleMesh& mesh, const SourceSpec& spec,
                        const RunControl& control);
MeshGrid points_level_set(const std::vector<Vec3>& points, const SourceSpec& spec,
                          const RunControl& control);

// A level set as a surface source, with the kind's defaults (interior, flatness).
LoadedSource level_set_source(MeshGrid&& g, const SourceSpec& spec, SourceKind kind);

}  // namespace ridges
