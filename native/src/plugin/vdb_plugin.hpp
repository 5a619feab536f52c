// The entry points whose code needs OpenVDB, as a table that libridges_vdb.so (vdb_plugin.cpp)
// hands to whoever loads it (vdb_loader.cpp). Debian links libopenvdb with BIND_NOW, and its
// ~69,000 symbolic relocations cost every process that loads it about 45 ms: the library and
// the CLI load it only when a source needs it (meshes, point clouds, VDB files, `convert`,
// --surface-mesh), so a polynomial, a .rbs model or an NRRD volume starts without it.
//
// Both sides are built together from the same sources, so the table passes C++ types by their
// layout. A module of another build is refused: kBuild is a hash of every source of native/
// (cmake/build_id.cmake), the same on both sides only when they were built from the same code
// (a reinstalled Blender add-on keeps the old libridges.so mapped while the new module is
// there). Nothing is thrown across it: the module catches, the loader throws again
// (ridges::Error, ridges::Cancelled or std::bad_alloc).
#pragma once

#include <string>
#include <vector>

#include "ridges/meshing/isosurface_mesh.hpp"
#include "ridges/readers/convert.hpp"
#include "ridges/readers/load_source.hpp"
#include "ridges/readers/mesh_source.hpp"
#include "ridges/readers/vdb_module.hpp"
#include "ridges/readers/vdb_source.hpp"
#include "ridges/readers/volume_files.hpp"
#include "ridges/run_control.hpp"
#include "ridges_build_id.hpp"  // generated: RIDGES_BUILD_ID

namespace ridges::vdb_plugin {

inline constexpr int kAbi = 2;  // raise on any change to Table itself
inline constexpr const char* kBuild = RIDGES_BUILD_ID;
inline constexpr const char* kModuleName = "libridges_vdb.so";
inline constexpr const char* kTableSymbol = "ridges_vdb_plugin_table";

enum class Outcome { Ok, Error, Cancelled, OutOfMemory };
struct Failure {
  Outcome outcome = Outcome::Ok;
  std::string message;  // Outcome::Error's
};

// One per entry point of the public headers, with the result as the last argument.
struct Table {
  int abi = kAbi;
  const char* build = kBuild;
  Failure (*list_vdb_grids)(const std::string& path, std::vector<VdbGridInfo>& out);
  Failure (*load_vdb)(const std::string& path, const SourceSpec& spec, LoadedSource& out);
  Failure (*mesh_to_surface)(const TriangleMesh& mesh, const SourceSpec& spec,
                             const RunControl& control, LoadedSource& out);
  Failure (*points_to_surface)(const std::vector<Vec3>& points, const SourceSpec& spec,
                               const RunControl& control, LoadedSource& out);
  Failure (*convert_to_vdb)(const SourceSpec& input, const std::string& output,
                            const RunControl& control, std::vector<std::string>& out);
  Failure (*write_volume_vdb)(const VolumeData& volume, const std::string& path,
                              const std::string& grid_name, bool level_set);
  Failure (*isosurface_mesh)(const Surface& surface, const SurfaceCells& cells, double spacing,
                             SurfaceMesh& out);
};

}  // namespace ridges::vdb_plugin
