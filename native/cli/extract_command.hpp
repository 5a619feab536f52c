// `ridges extract SOURCE -o result.json [--vtk FILE] [--obj FILE]`: the whole extraction.
#pragma once

#include <CLI/CLI.hpp>

namespace ridges::cli {

void add_extract_command(CLI::App& app);

}  // namespace ridges::cli
