// The OpenVDB entry points of the public headers for the library and the CLI: each loads
// libridges_vdb.so on first use (vdb_plugin.hpp says why) and calls it. The module is looked for
// beside the object this code is in (libridges.so in the add-on's folder), then in ../lib (the
// CLI in build/bin), unless RIDGES_VDB_PLUGIN names it. It is never unloaded: the fields and
// results it makes keep code of its in their virtual tables and deleters.
#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <new>
#include <string>

#include "ridges/error.hpp"
#include "vdb_plugin.hpp"

namespace ridges {

namespace {

using vdb_plugin::Failure;
using vdb_plugin::Outcome;
using vdb_plugin::Table;

std::vector<std::string> candidates() {
  if (const char* path = std::getenv("RIDGES_VDB_PLUGIN"); path && *path) return {path};
  Dl_info info{};
  if (!dladdr(reinterpret_cast<const void*>(&candidates), &info) || !info.dli_fname)
    return {vdb_plugin::kModuleName};
  const std::filesystem::path here = std::filesystem::path(info.dli_fname).parent_path();
  return {(here / vdb_plugin::kModuleName).string(),
          (here / ".." / "lib" / vdb_plugin::kModuleName).string()};
}

const Table* load_table() {
  std::string errors;
  for (const std::string& path : candidates()) {
    if (!std::filesystem::exists(path)) {
      errors += "\n  " + path + ": no such file";
      continue;
    }
    void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!module) {
      errors += "\n  " + std::string(dlerror());
      continue;
    }
    using Getter = const Table* (*)();
    const auto get = reinterpret_cast<Getter>(dlsym(module, vdb_plugin::kTableSymbol));
    const Table* table = get ? get() : nullptr;
    if (!table || table->abi != vdb_plugin::kAbi) {
      errors += "\n  " + path + ": not a module of this build of Ridges";
      continue;
    }
    return table;
  }
  throw Error("the OpenVDB readers (" + std::string(vdb_plugin::kModuleName) +
              ") could not be loaded; meshes, point clouds and VDB files need them:" + errors);
}

const Table& table() {
  static const Table* const loaded = load_table();  // thrown again on the next call if it fails
  return *loaded;
}

void rethrow(const Failure& f) {
  switch (f.outcome) {
    case Outcome::Ok:
      return;
    case Outcome::Cancelled:
      throw Cancelled();
    case Outcome::OutOfMemory:
      throw std::bad_alloc();
    case Outcome::Error:
      break;
  }
  throw Error(f.message);
}

}  // namespace

std::vector<VdbGridInfo> list_vdb_grids(const std::string& path) {
  std::vector<VdbGridInfo> out;
  rethrow(table().list_vdb_grids(path, out));
  return out;
}

LoadedSource load_vdb(const std::string& path, const SourceSpec& spec) {
  LoadedSource out;
  rethrow(table().load_vdb(path, spec, out));
  return out;
}

LoadedSource mesh_to_surface(const TriangleMesh& mesh, const SourceSpec& spec,
                             const RunControl& control) {
  LoadedSource out;
  rethrow(table().mesh_to_surface(mesh, spec, control, out));
  return out;
}

LoadedSource points_to_surface(const std::vector<Vec3>& points, const SourceSpec& spec,
                               const RunControl& control) {
  LoadedSource out;
  rethrow(table().points_to_surface(points, spec, control, out));
  return out;
}

std::vector<std::string> convert_to_vdb(const SourceSpec& input, const std::string& output,
                                        const RunControl& control) {
  std::vector<std::string> out;
  rethrow(table().convert_to_vdb(input, output, control, out));
  return out;
}

void write_volume_vdb(const VolumeData& volume, const std::string& path,
                      const std::string& grid_name, bool level_set) {
  rethrow(table().write_volume_vdb(volume, path, grid_name, level_set));
}

SurfaceMesh isosurface_mesh(const Surface& surface, const SurfaceCells& cells, double spacing) {
  SurfaceMesh out;
  rethrow(table().isosurface_mesh(surface, cells, spacing, out));
  return out;
}

}  // namespace ridges
