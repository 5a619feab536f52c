// Volume files in: NRRD (attached or detached header, raw or gzip, through teem), NIfTI-1
// (.nii, .nii.gz, through nifticlib) and headerless raw volumes.
#pragma once

#include <string>
#include <vector>

#include "ridges/field/dense_grid.hpp"
#include "ridges/readers/load_source.hpp"
#include "ridges/rigid_motion.hpp"

namespace ridges {

// A voxel grid with world spacing and origin along its own axes, and the rotation that takes
// those axes to the world's (identity for axis-aligned scans).
struct VolumeData {
  DenseGrid grid;
  RigidMotion world_from_grid;
  std::vector<std::string> notices;  // repairs the reader made (e.g. a missing voxel size)
};

VolumeData read_nrrd(const std::string& path);
VolumeData read_nifti(const std::string& path);
VolumeData read_raw(const std::string& path, const RawSpec& spec);

// Writes a float grid (fog volume named `grid_name`, or a level set) with its transform, as
// Blender's Volume object and other VDB readers import it.
void write_volume_vdb(const VolumeData& volume, const std::string& path,
                      const std::string& grid_name, bool level_set);

}  // namespace ridges
