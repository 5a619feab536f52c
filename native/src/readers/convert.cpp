#include "ridges/readers/convert.hpp"

#include <filesystem>

#include "memory_guard.hpp"
#include "mesh_grids.hpp"
#include "ridges/error.hpp"
#include "ridges/readers/file_type.hpp"
#include "ridges/readers/vdb_source.hpp"
#include "ridges/readers/volume_files.hpp"
#include "vdb_files.hpp"

namespace ridges {

namespace {

std::vector<std::string> write_volume(const VolumeData& volume, const std::string& output) {
  write_volume_vdb(volume, output, "density", false);
  return volume.notices;
}

}  // namespace

std::vector<std::string> convert_to_vdb(const SourceSpec& in, const std::string& output,
                                        const RunControl& control) {
  if (file_extension(output) != ".vdb") throw Error(output + ": the output must be a .vdb file");
  if (in.path.empty()) throw Error("convert needs an input file");
  if (!std::filesystem::exists(in.path)) throw Error(in.path + ": no such file");
  const MemoryBudget budget(in.max_memory);
  MeshGrid g;
  switch (file_type(in.path)) {
    case FileType::Nrrd:
      return write_volume(read_nrrd(in.path), output);
    case FileType::Nifti:
      return write_volume(read_nifti(in.path), output);
    case FileType::Raw:
      return write_volume(read_raw(in.path, in.raw), output);
    case FileType::Points:
      g = points_level_set(read_point_file(in.path), in, control);
      break;
    case FileType::Mesh: {
      TriangleMesh mesh = read_mesh_file(in.path);
      g = mesh.faces.empty() ? points_level_set(vertices_of(mesh), in, control)
                             : mesh_level_set(mesh, in, control);
      break;
    }
    default:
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
