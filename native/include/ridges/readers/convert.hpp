// `ridges convert`: any volume, mesh or point cloud source written as a float VDB grid with its
// transform, which Blender's Volume object imports.
#pragma once

#include <string>
#include <vector>

#include "ridges/readers/load_source.hpp"

namespace ridges {

// Returns notices for the user. Throws ridges::Error.
std::vector<std::string> convert_to_vdb(const SourceSpec& input, const std::string& output,
                                        const RunControl& control = {});

}  // namespace ridges
