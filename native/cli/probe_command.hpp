// `ridges probe SOURCE --points FILE`: projects points onto the surface and prints their local
// differential geometry as a JSON array.
#pragma once

#include <CLI/CLI.hpp>

namespace ridges::cli {

void add_probe_command(CLI::App& app);

}  // namespace ridges::cli
