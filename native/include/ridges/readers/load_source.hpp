// One entry point for every front end: turns what the user named (a file of any supported type,
// or a polynomial on a box) into a Surface, choosing the reader by file type.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ridges/box.hpp"
#include "ridges/rigid_motion.hpp"
#include "ridges/run_control.hpp"
#include "ridges/surface/surface.hpp"

namespace ridges {

class InputProximity;  // extract/input_proximity.hpp

// A headerless volume: dimensions and voxel type come from the user.
struct RawSpec {
  Index3 size{0, 0, 0};
  std::string type;  // int8 uint8 int16 uint16 int32 uint32 float32 float64
  Vec3 spacing{1, 1, 1};
  Vec3 origin{0, 0, 0};
  bool big_endian = false;
};

struct SourceSpec {
  std::string path;                  // a file; or empty when `polynomial` is set
  std::string polynomial;            // an expression in x, y, z
  std::optional<Box> box;            // required with `polynomial`
  std::optional<double> iso;         // unset: the source's default
  std::optional<Interior> interior;  // unset: the source's default (DESIGN.md section 1)
  std::string grid;                  // VDB grid name (default: the first scalar grid)
  // The size of the smallest feature that counts, in model units (0: from the data: a few median
  // edges of a mesh; a volume as given). Closed meshes and point clouds, NRRD / NIfTI / raw and
  // VDB volumes (those copied dense) so far.
  double scale = 0;
  int resolution = 0;  // meshes and point clouds: voxels along the longest side (0: automatic;
                       // 128 for point clouds and open meshes wound both ways)
  int smoothing = -1;  // meshes and point clouds: Gaussian passes on the distance field
                       // (-1: the kind's default, source_defaults.hpp; 0: none)
  int degree = 5;      // B-spline degree of grid sources
  RawSpec raw;         // for .raw files
  // GB the readers may plan for: a source that needs more is refused before the work (0: 80 %
  // of the machine's memory).
  double max_memory = 0;
};

struct LoadedSource {
  Surface surface;
  std::string kind;                  // polynomial, bspline-model, vdb, mesh, points, nrrd, ...
  RigidMotion world_from_field;      // results are mapped by it to the source's world
  std::vector<std::string> notices;  // things the user should know (defaults taken, repairs)
  double feature_scale = 0;          // the scale the field was made for (0: as given)
  double noise = 0;           // rms distance of the input from the field's surface (0: exact)
  double slope_noise = 0;     // ExtractionOptions::slope_noise (0: from noise and scale)
  double sample_spacing = 0;  // ExtractionOptions::sample_spacing (meshes, point clouds)
  double flat_curvature = 0;  // suggested ExtractionOptions::flat_curvature (source_defaults.hpp)
  // Fitted fields: where the input lies, in field coordinates (ExtractionOptions::input).
  std::shared_ptr<const InputProximity> input;
};

// File types by extension (file_type.hpp): .rbs, .vdb, .nrrd/.nhdr, .nii/.nii.gz, .raw,
// .obj/.ply/.off/.stl (meshes; a .ply without faces is a point cloud), .xyz (points). Throws
// ridges::Error for a missing, unreadable, corrupt or unsupported source, ridges::Cancelled
// through `control` (mesh and point conversions report their progress to it).
LoadedSource load_source(const SourceSpec& spec, const RunControl& control = {});

}  // namespace ridges
