// One entry point for every front end: turns what the user named (a file, or a polynomial on a
// box) into a Surface, choosing the reader by file type.
#pragma once

#include <optional>
#include <string>

#include "ridges/box.hpp"
#include "ridges/surface.hpp"

namespace ridges {

struct SourceSpec {
  std::string path;        // a file; or empty when `polynomial` is set
  std::string polynomial;  // an expression in x, y, z
  std::optional<Box> box;  // required with `polynomial`
  double iso = 0.0;
  std::optional<Interior> interior;  // unset: the source's default (DESIGN.md section 1)
};

struct LoadedSource {
  Surface surface;
  std::string kind;  // "polynomial", "bspline-model"
};

// Throws ridges::Error for a missing, unreadable or unsupported source.
LoadedSource load_source(const SourceSpec& spec);

}  // namespace ridges
