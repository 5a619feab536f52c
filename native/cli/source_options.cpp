#include "source_options.hpp"

#include "ridges/error.hpp"
#include "ridges/readers/file_type.hpp"

namespace ridges::cli {

void SourceOptions::add_to(CLI::App& command) {
  command.add_option("SOURCE", path,
                     "Input file: .vdb, .nrrd/.nhdr, .nii/.nii.gz, .raw, .obj/.ply/.off/.stl mesh, "
                     ".xyz points, .rbs B-spline model");
  polynomial_option =
      command.add_option("--polynomial", polynomial,
                         "Polynomial in x, y, z, e.g. 'x^4-5*x^2+y^4-5*y^2+z^4-5*z^2+11.8'");
  command.add_option("--box", box, "Box of the polynomial: XMIN XMAX YMIN YMAX ZMIN ZMAX")
      ->expected(6);
  iso_option = command.add_option("--iso", iso,
                                  "Isovalue a of the surface f = a (default per source: 0 for "
                                  "distance fields and polynomials, mid-range for volumes)");
  command
      .add_option("--interior", interior,
                  "Interior side: below (f < a) or above (f > a); default per source")
      ->check(CLI::IsMember({"below", "above"}));
  command.add_option("--grid", grid, "VDB grid name (default: the first scalar grid)");
  command.add_option("--scale", scale,
                     "Feature scale: the size of the smallest feature that counts, in model "
                     "units. Closed meshes: default from the mesh, at least 3 median edge "
                     "lengths, more where its vertices are noisy. Volumes (NRRD, NIfTI, raw, VDB): "
                     "default as given; a larger scale smooths the voxels first (Gaussian, "
                     "per-axis spacing honoured). Closed point clouds: as meshes, from the "
                     "point spacing (open ones, and with --smoothing or --resolution: the "
                     "distance field of spheres)");
  command.add_option("--resolution", resolution,
                     "Advanced: knots along a mesh's longest side (default: three per feature "
                     "scale; 128 voxels for point clouds and for open meshes wound both ways)");
  command.add_option("--smoothing", smoothing,
                     "Open meshes wound both ways, and point clouds as the distance field of "
                     "spheres (asks for it): Gaussian passes (one voxel) on the distance field "
                     "(default 1 for meshes, 2 for point clouds; 0: none)");
  command.add_option("--max-memory", max_memory,
                     "Memory budget in GB: a source whose fields need more is refused before the "
                     "work, with what to lower (default: 80 % of this machine's memory)");
  command.add_option("--degree", degree, "B-spline degree of grid sources (3..7)")
      ->capture_default_str();
  command.add_option("--raw-size", raw_size, "Raw volumes: NX NY NZ")->expected(3);
  command.add_option("--raw-type", raw_type,
                     "Raw volumes: int8 uint8 int16 uint16 int32 uint32 float32 float64");
  command.add_option("--raw-spacing", raw_spacing, "Raw volumes: voxel spacing SX SY SZ")
      ->expected(3);
  command.add_option("--raw-origin", raw_origin, "Raw volumes: origin X Y Z")->expected(3);
  command.add_flag("--raw-big-endian", raw_big_endian, "Raw volumes: big-endian samples");
}

SourceSpec SourceOptions::spec() const {
  SourceSpec s;
  s.path = path;
  s.polynomial = polynomial;
  if (polynomial_option && polynomial_option->count() > 0 && polynomial.empty())
    throw Error("--polynomial is empty: give an expression in x, y, z");
  if (!box.empty()) {
    s.box = Box{{box[0], box[2], box[4]}, {box[1], box[3], box[5]}};
    if (polynomial.empty()) throw Error("--box only applies to --polynomial");
  }
  if (!grid.empty() && file_type(path) != FileType::Vdb)
    throw Error("--grid applies to .vdb files only");
  if (iso_option && iso_option->count() > 0) s.iso = iso;
  s.grid = grid;
  s.scale = scale;
  s.resolution = resolution;
  s.smoothing = smoothing;
  s.degree = degree;
  s.max_memory = max_memory;
  if (!raw_size.empty()) s.raw.size = {raw_size[0], raw_size[1], raw_size[2]};
  s.raw.type = raw_type;
  if (!raw_spacing.empty()) s.raw.spacing = {raw_spacing[0], raw_spacing[1], raw_spacing[2]};
  if (!raw_origin.empty()) s.raw.origin = {raw_origin[0], raw_origin[1], raw_origin[2]};
  s.raw.big_endian = raw_big_endian;
  if (interior == "below") s.interior = Interior::Below;
  if (interior == "above") s.interior = Interior::Above;
  return s;
}

}  // namespace ridges::cli
