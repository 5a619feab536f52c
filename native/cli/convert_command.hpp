// `ridges convert IN OUT.vdb`: a volume, mesh or point cloud as a float VDB grid.
#pragma once

#include <CLI/CLI.hpp>

namespace ridges::cli {

void add_convert_command(CLI::App& app);

}  // namespace ridges::cli
