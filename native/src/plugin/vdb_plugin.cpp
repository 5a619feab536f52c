// libridges_vdb.so: the OpenVDB entry points (vdb_plugin.hpp) behind a table, each one catching
// what it throws. Its only export is the table's getter.
#include "vdb_plugin.hpp"

#include <new>

namespace ridges::vdb_plugin {

namespace {

template <typename Call>
Failure guarded(const Call& call) {
  try {
    call();
    return {};
  } catch (const Cancelled&) {
    return {Outcome::Cancelled, {}};
  } catch (const std::bad_alloc&) {
    return {Outcome::OutOfMemory, {}};
  } catch (const std::exception& e) {
    return {Outcome::Error, e.what()};
  } catch (...) {
    return {Outcome::Error, "unknown error in the OpenVDB readers"};
  }
}

const Table kTable = {
    kAbi,
    kBuild,
    [](const std::string& path, std::vector<VdbGridInfo>& out) {
      return guarded([&] { out = list_vdb_grids(path); });
    },
    [](const std::string& path, const SourceSpec& spec, LoadedSource& out) {
      return guarded([&] { out = load_vdb(path, spec); });
    },
    [](const TriangleMesh& mesh, const SourceSpec& spec, const RunControl& control,
       LoadedSource& out) { return guarded([&] { out = mesh_to_surface(mesh, spec, control); }); },
    [](const std::vector<Vec3>& points, const SourceSpec& spec, const RunControl& control,
       LoadedSource& out) {
      return guarded([&] { out = points_to_surface(points, spec, control); });
    },
    [](const SourceSpec& input, const std::string& output, const RunControl& control,
       std::vector<std::string>& out) {
      return guarded([&] { out = convert_to_vdb(input, output, control); });
    },
    [](const VolumeData& volume, const std::string& path, const std::string& grid_name,
       bool level_set) {
      return guarded([&] { write_volume_vdb(volume, path, grid_name, level_set); });
    },
    [](const Surface& surface, const SurfaceCells& cells, double spacing, SurfaceMesh& out) {
      return guarded([&] { out = isosurface_mesh(surface, cells, spacing); });
    },
};

}  // namespace

}  // namespace ridges::vdb_plugin

extern "C" __attribute__((visibility("default"))) const ridges::vdb_plugin::Table*
ridges_vdb_plugin_table() {
  return &ridges::vdb_plugin::kTable;
}
