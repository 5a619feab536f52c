// The source options every subcommand shares: a file path, or --polynomial EXPR --box ...;
// --iso A; --interior below|above.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "ridges/sources/load_source.hpp"

namespace ridges::cli {

struct SourceOptions {
  std::string path;
  std::string polynomial;
  std::vector<double> box;
  double iso = 0.0;
  std::string interior;  // "", "below", "above"

  void add_to(CLI::App& command);
  SourceSpec spec() const;  // throws ridges::Error for inconsistent options
};

}  // namespace ridges::cli
