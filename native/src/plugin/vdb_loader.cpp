// The OpenVDB entry points of the public headers for the library and the CLI: each loads
// libridges_vdb.so on first use (vdb_plugin.hpp says why) and calls it. The module is looked for
// beside the object this code is in (libridges.so in the add-on's folder; the CLI's executable,
// then its ../lib), with symbolic links resolved, unless RIDGES_VDB_PLUGIN names it. It is never
// unloaded once accepted: the fields and results it makes keep its code in their virtual tables
// and deleters.
#include <dlfcn.h>
#include <link.h>

#include <cstdlib>
#include <cstring>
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

// The folders to look in, absolute: for a shared library its own (dladdr's name is the one it
// was loaded by, which may be relative to the working directory then, hence a static computed
// at load time), for the executable (dladdr gives argv[0] for it) /proc/self/exe's, then ../lib.
std::vector<std::filesystem::path> home_folders() {
  Dl_info info{};
  link_map* map = nullptr;
  std::error_code error;
  if (dladdr1(reinterpret_cast<const void*>(&home_folders), &info, reinterpret_cast<void**>(&map),
              RTLD_DL_LINKMAP) &&
      map && map->l_name && *map->l_name) {
    const std::filesystem::path self = std::filesystem::canonical(map->l_name, error);
    if (!error) return {self.parent_path()};
  }
  const std::filesystem::path exe = std::filesystem::canonical("/proc/self/exe", error);
  if (error) return {};
  return {exe.parent_path(), exe.parent_path().parent_path() / "lib"};
}
const std::vector<std::filesystem::path> kHomeFolders = home_folders();

std::vector<std::string> candidates() {
  if (const char* path = std::getenv("RIDGES_VDB_PLUGIN"); path && *path) return {path};
  std::vector<std::string> out;
  for (const auto& folder : kHomeFolders)
    out.push_back((folder / vdb_plugin::kModuleName).string());
  if (out.empty()) out.push_back(vdb_plugin::kModuleName);  // the loader's own search
  return out;
}

const Table* load_table() {
  std::string errors;
  for (const std::string& path : candidates()) {
    void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!module) {
      const char* why = dlerror();
      errors += "\n  " + (why ? std::string(why) : path + ": cannot be loaded");
      continue;
    }
    using Getter = const Table* (*)();
    const auto get = reinterpret_cast<Getter>(dlsym(module, vdb_plugin::kTableSymbol));
    const Table* table = get ? get() : nullptr;
    if (!table || table->abi != vdb_plugin::kAbi ||
        std::strcmp(table->build, vdb_plugin::kBuild) != 0) {
      errors += "\n  " + path + ": not the module of this build of Ridges";
      dlclose(module);
      continue;
    }
    return table;
  }
  throw Error("the OpenVDB readers (" + std::string(vdb_plugin::kModuleName) +
              ") could not be loaded; meshes, point clouds, VDB files, `convert` and the "
              "surface mesh (--surface-mesh, the add-on's Isosurface) need them:" +
              errors);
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

void require_vdb_module() {
  table();
}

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
