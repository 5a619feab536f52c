// The source options every subcommand shares: a file path, or --polynomial EXPR --box ...;
// --iso A; --interior below|above.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "ridges/readers/load_source.hpp"

namespace ridges::cli {

struct SourceOptions {
  std::string path;
  std::string polynomial;
  std::vector<double> box;
  double iso = 0.0;
  CLI::Option* iso_option = nullptr;  // iso counts only when given
  CLI::Option* polynomial_option = nullptr;
  std::string interior;  // "", "below", "above"
  std::string grid;
  int resolution = SourceSpec{}.resolution;
  double scale = SourceSpec{}.scale;
  int smoothing = SourceSpec{}.smoothing;  // -1: the source's default
  int degree = SourceSpec{}.degree;
  double max_memory = 0;
  std::vector<int> raw_size;
  std::string raw_type;
  std::vector<double> raw_spacing, raw_origin;
  bool raw_big_endian = false;

  void add_to(CLI::App& command);
  SourceSpec spec() const;  // throws ridges::Error for inconsistent options
};

}  // namespace ridges::cli
