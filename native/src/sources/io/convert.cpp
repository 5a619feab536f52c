#include "ridges/sources/convert.hpp"

#include <filesystem>

#include "mesh_grids.hpp"
#include "ridges/error.hpp"
#include "ridges/sources/vdb_source.hpp"
#include "ridges/sources/volume_files.hpp"
#include "vdb_files.hpp"

namespace ridges {

namespace {
std::string lower_name(const std::string& path) {
  std::string s = std::filesystem::path(path).filename().string();
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
bool ends_with(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}
}  // namespace

std::vector<std::string> convert_to_vdb(const SourceSpec& in, const std::string& output) {
  if (!ends_with(lower_name(output), ".vdb"))
    throw Error(output + ": the output must be a .vdb file");
  if (in.path.empty()) throw Error("convert needs an input file");
  if (!std::filesystem::exists(in.path)) throw Error(in.path + ": no such file");
  const std::string name = lower_name(in.path);
  if (ends_with(name, ".nrrd") || ends_with(name, ".nhdr")) {
    write_volume_vdb(read_nrrd(in.path), output, "density", false);
    return {};
  }
  if (ends_with(name, ".nii") || ends_with(name, ".nii.gz")) {
    write_volume_vdb(read_nifti(in.path), output, "density", false);
    return {};
  }
  if (ends_with(name, ".raw")) {
    write_volume_vdb(read_raw(in.path, in.raw), output, "density", false);
    return {};
  }
  MeshGrid g;
  if (ends_with(name, ".xyz")) {
    g = points_level_set(read_point_file(in.path), in);
  } else if (ends_with(name, ".obj") || ends_with(name, ".ply") || ends_with(name, ".off") ||
             ends_with(name, ".stl")) {
    TriangleMesh mesh = read_mesh_file(in.path);
    g = mesh.faces.empty() ? points_level_set(read_point_file(in.path), in)
                           : mesh_level_set(mesh, in);
  } else {
    throw Error(in.path +
                ": convert reads volumes (.nrrd .nhdr .nii .nii.gz .raw), meshes "
                "(.obj .ply .off .stl) and point clouds (.xyz)");
  }
  g.grid->setName("surface");
  g.grid->setGridClass(openvdb::GRID_LEVEL_SET);
  write_vdb_grid(g.grid, output);
  return g.notices;
}

}  // namespace ridges
