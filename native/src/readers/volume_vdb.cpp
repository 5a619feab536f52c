// The OpenVDB half of volume_files.hpp: a volume written as a float VDB grid (`ridges
// convert`), apart so that the readers of NRRD, NIfTI and raw volumes need no OpenVDB.
#include <openvdb/openvdb.h>

#include <algorithm>

#include "ridges/readers/volume_files.hpp"
#include "vdb_files.hpp"

namespace ridges {

void write_volume_vdb(const VolumeData& volume, const std::string& path,
                      const std::string& grid_name, bool level_set) {
  initialize_openvdb();
  const DenseGrid& g = volume.grid;
  const double background =
      level_set ? 3.0 * std::min({g.spacing.x, g.spacing.y, g.spacing.z}) : 0.0;
  auto grid = openvdb::FloatGrid::create(static_cast<float>(background));
  grid->setName(grid_name);
  grid->setGridClass(level_set ? openvdb::GRID_LEVEL_SET : openvdb::GRID_FOG_VOLUME);
  // world = R (origin + S ijk): row-vector matrix for OpenVDB.
  openvdb::Mat4d m = openvdb::Mat4d::identity();
  const RigidMotion& w = volume.world_from_grid;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(c, r) = w.R[r][c] * g.spacing[c];
    m(3, r) = w.apply(g.origin)[r];
  }
  grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
  auto acc = grid->getAccessor();
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const double value =
            g.values[i + g.size[0] * (j + static_cast<std::size_t>(g.size[1]) * k)];
        // Every voxel is stored: the field must not change where the data equals the background.
        acc.setValue(openvdb::Coord(i, j, k), static_cast<float>(value));
      }
  write_vdb_grid(grid, path);
}

}  // namespace ridges
