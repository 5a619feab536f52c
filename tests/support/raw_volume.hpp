// A voxel grid written as a float64 .raw file and the SourceSpec that reads it back in the
// grid's own frame (tests and benches that build volumes in memory).
#pragma once

#include <cstdio>
#include <string>

#include "ridges/error.hpp"
#include "ridges/field/dense_grid.hpp"
#include "ridges/readers/load_source.hpp"

namespace ridges::test {

// Sets spec.path and spec.raw; throws ridges::Error when the file cannot be written.
inline void write_raw_volume(const DenseGrid& g, const std::string& path, SourceSpec& spec) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw Error("cannot write " + path);
  const std::size_t written = std::fwrite(g.values.data(), sizeof(double), g.values.size(), f);
  std::fclose(f);
  if (written != g.values.size()) throw Error("cannot write " + path);
  spec.path = path;
  spec.raw.size = g.size;
  spec.raw.type = "float64";
  spec.raw.spacing = g.spacing;
  spec.raw.origin = g.origin;
}

}  // namespace ridges::test
