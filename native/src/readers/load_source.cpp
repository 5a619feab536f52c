#include "ridges/readers/load_source.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include "memory_guard.hpp"
#include "ridges/error.hpp"
#include "ridges/field/bspline_model_file.hpp"
#include "ridges/field/polynomial_field.hpp"
#include "ridges/readers/file_type.hpp"
#include "ridges/readers/mesh_source.hpp"
#include "ridges/readers/source_defaults.hpp"
#include "ridges/readers/vdb_source.hpp"
#include "ridges/readers/volume_files.hpp"
#include "ridges/readers/volume_noise.hpp"

namespace ridges {

namespace {

// A density volume: interior above; without --iso, the middle of the value range.
LoadedSource volume_source(VolumeData&& v, const SourceSpec& spec, const std::string& kind) {
  LoadedSource out;
  out.kind = kind;
  out.world_from_field = v.world_from_grid;
  out.notices = v.notices;
  out.surface.interior = spec.interior.value_or(source_defaults(SourceKind::Volume).interior);
  if (spec.iso) {
    out.surface.iso = *spec.iso;
  } else {
    const auto [lo, hi] = std::minmax_element(v.grid.values.begin(), v.grid.values.end());
    out.surface.iso = 0.5 * (*lo + *hi);
    out.notices.push_back("no --iso given: using the middle of the value range, " +
                          std::to_string(out.surface.iso));
  }
  // A feature scale above the B-spline's own smooths the voxels first (volume_noise.hpp); the
  // default keeps the volume as given.
  const Vec3 blur =
      spec.scale > 0 ? scale_blur(v.grid.spacing, spec.scale, spec.degree) : Vec3{0, 0, 0};
  // The scan's own noise, measured in the voxels as read (over blocks as wide as the smoothing
  // too: scanners correlate it), for the confidence stage; then the voxels become the field's
  // coefficients (moved, not copied: a volume is held once).
  const VoxelNoiseSample raw =
      sample_voxel_noise(v.grid, out.surface.iso, noise_block_width(spec.degree, blur));
  if (spec.scale > 0) blur_grid(v.grid, blur);
  out.surface.field =
      std::make_shared<BSplineField>(make_grid_field(std::move(v.grid), spec.degree));
  const VolumeNoise noise =
      volume_noise(raw, *out.surface.field, out.surface.iso, spec.degree, blur);
  weigh_by_noise(out, noise);
  return out;
}

}  // namespace

LoadedSource load_source(const SourceSpec& spec, const RunControl& control) {
  const MemoryBudget budget(spec.max_memory);
  if (spec.iso && !std::isfinite(*spec.iso)) throw Error("the isovalue is not finite");
  const bool has_file = !spec.path.empty(), has_polynomial = !spec.polynomial.empty();
  if (has_file == has_polynomial)
    throw Error("give exactly one source: a file, or --polynomial EXPR --box ...");
  if (has_polynomial) {
    if (!spec.box)
      throw Error("a polynomial source needs a box (--box XMIN XMAX YMIN YMAX ZMIN ZMAX)");
    LoadedSource out;
    // The field's frame sits at the box centre: a box far from the origin (x near 1e6) would
    // otherwise lose the surface's digits in the Bernstein conversion.
    const Box& box = *spec.box;
    validate_box(box);
    const Vec3 centre = 0.5 * (box.lo + box.hi);
    Polynomial p = parse_polynomial(spec.polynomial);
    if (centre.x != 0 || centre.y != 0 || centre.z != 0) p = p.translated(centre);
    out.surface.field = std::make_shared<BSplineField>(
        make_polynomial_field(p, Box{box.lo - centre, box.hi - centre}));
    out.world_from_field.t = centre;
    out.surface.iso = spec.iso.value_or(0.0);
    out.surface.interior = spec.interior.value_or(source_defaults(SourceKind::Polynomial).interior);
    out.kind = "polynomial";
    return out;
  }
  if (!std::filesystem::exists(spec.path)) throw Error(spec.path + ": no such file");
  if (std::filesystem::is_directory(spec.path)) throw Error(spec.path + ": is a folder");
  switch (file_type(spec.path)) {
    case FileType::BSplineModel: {
      BSplineModel model = read_bspline_model(spec.path);
      LoadedSource out;
      out.surface.field = std::make_shared<BSplineField>(std::move(model.field));
      out.surface.iso = spec.iso.value_or(0.0);
      out.surface.interior = spec.interior.value_or(
          model.interior.value_or(source_defaults(SourceKind::BSplineModel).interior));
      out.kind = "bspline-model";
      return out;
    }
    case FileType::Vdb:
      return load_vdb(spec.path, spec);
    case FileType::Nrrd:
      return volume_source(read_nrrd(spec.path), spec, "nrrd");
    case FileType::Nifti:
      return volume_source(read_nifti(spec.path), spec, "nifti");
    case FileType::Raw:
      return volume_source(read_raw(spec.path, spec.raw), spec, "raw");
    case FileType::Points:
      return points_to_surface(read_point_file(spec.path), spec, control);
    case FileType::Mesh: {
      TriangleMesh mesh = read_mesh_file(spec.path);
      if (mesh.faces.empty() && file_extension(spec.path) == ".ply")
        return points_to_surface(vertices_of(mesh), spec, control);
      return mesh_to_surface(mesh, spec, control);
    }
    case FileType::Unknown:
      break;
  }
  throw Error(spec.path + ": unsupported file type '" + file_extension(spec.path) +
              "' (supported: " + supported_extensions() + ")");
}

}  // namespace ridges
