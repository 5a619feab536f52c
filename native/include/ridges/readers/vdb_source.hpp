// OpenVDB volumes in, without OpenVDB in this header: a grid becomes a B-spline field whose
// coefficients stay in the sparse VDB tree (memory follows the active voxels).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ridges/readers/load_source.hpp"

namespace ridges {

struct VdbGridInfo {
  std::string name, type, grid_class;  // e.g. "density", "float", "fog volume"
};

// Throws ridges::Error for a missing or corrupt file.
std::vector<VdbGridInfo> list_vdb_grids(const std::string& path);

// Level sets: interior below, iso 0; fog volumes and others: interior above, iso 0.5 of the
// largest value unless given. A missing grid name lists the grids the file has.
LoadedSource load_vdb(const std::string& path, const SourceSpec& spec);

}  // namespace ridges
