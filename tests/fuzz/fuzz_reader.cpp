// libFuzzer target for one reader, chosen at build time by RIDGES_FUZZ_READER: the input is
// written to a file of the reader's type and read. Any exception derived from ridges::Error is
// a clean refusal, and so is std::bad_alloc (every front end turns it into "out of memory";
// corrupt VDB files make OpenVDB ask for terabytes, refused by the allocator limit that
// scripts/fuzz.sh and the replay tests set); a crash, a hang, a sanitizer report or any other
// exception is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <new>
#include <string>
#include <string_view>

#include "ridges/error.hpp"
#include "ridges/field/bspline_model_file.hpp"
#include "ridges/field/polynomial.hpp"
#include "ridges/readers/load_source.hpp"
#include "ridges/readers/mesh_files.hpp"
#include "ridges/readers/vdb_source.hpp"
#include "ridges/readers/volume_files.hpp"

namespace {

// One file per process, named for the reader (its extension picks the parser).
const std::string& input_path() {
  static const std::string path =
      "/tmp/ridges-fuzz-" + std::to_string(getpid()) + "." + std::string(RIDGES_FUZZ_EXTENSION);
  return path;
}

void write_input(const std::uint8_t* data, std::size_t size) {
  std::ofstream out(input_path(), std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

void read_input(const std::uint8_t* data, std::size_t size) {
  const std::string_view kind = RIDGES_FUZZ_READER;
  if (kind == "polynomial") {
    ridges::parse_polynomial(std::string_view(reinterpret_cast<const char*>(data), size));
    return;
  }
  write_input(data, size);
  const std::string& path = input_path();
  if (kind == "mesh") {
    ridges::read_mesh_file(path);
  } else if (kind == "points") {
    ridges::read_point_file(path);
  } else if (kind == "nrrd") {
    ridges::read_nrrd(path);
  } else if (kind == "nifti") {
    ridges::read_nifti(path);
  } else if (kind == "vdb") {
    ridges::SourceSpec spec;
    spec.path = path;
    ridges::load_vdb(path, spec);
  } else if (kind == "rbs") {
    ridges::read_bspline_model(path);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    read_input(data, size);
  } catch (const ridges::Error&) {
    // Refused with a message: the expected outcome for most inputs.
  } catch (const std::bad_alloc&) {
    // Refused by the allocator: the front ends say "out of memory".
  }
  return 0;
}
