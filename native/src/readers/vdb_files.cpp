#include "vdb_files.hpp"

#include <mutex>

#include "ridges/error.hpp"

namespace ridges {

void initialize_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

void write_vdb_grid(openvdb::GridBase::Ptr grid, const std::string& path) {
  initialize_openvdb();
  try {
    openvdb::io::File file(path);
    file.write({grid});
    file.close();
  } catch (const openvdb::Exception& e) {
    throw Error(path + ": cannot write VDB (" + e.what() + ")");
  }
}

}  // namespace ridges
