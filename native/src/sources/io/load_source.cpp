#include "ridges/sources/load_source.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "ridges/error.hpp"
#include "ridges/sources/bspline_model_file.hpp"
#include "ridges/sources/mesh_source.hpp"
#include "ridges/sources/polynomial_field.hpp"
#include "ridges/sources/vdb_source.hpp"
#include "ridges/sources/volume_files.hpp"

namespace ridges {

namespace {

// ".nii.gz" counts as one extension.
std::string file_type(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  auto ends = [&](const std::string& s) {
    return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  if (ends(".nii.gz")) return ".nii.gz";
  return std::filesystem::path(name).extension().string();
}

// A density volume: interior above; without --iso, the middle of the value range.
LoadedSource volume_source(VolumeData&& v, const SourceSpec& spec, const std::string& kind) {
  LoadedSource out;
  out.kind = kind;
  out.world_from_field = v.world_from_grid;
  out.surface.interior = spec.interior.value_or(Interior::Above);
  if (spec.iso) {
    out.surface.iso = *spec.iso;
  } else {
    const auto [lo, hi] = std::minmax_element(v.grid.values.begin(), v.grid.values.end());
    out.surface.iso = 0.5 * (*lo + *hi);
    out.notices.push_back("no --iso given: using the middle of the value range, " +
                          std::to_string(out.surface.iso));
  }
  out.surface.field = std::make_shared<BSplineField>(make_grid_field(v.grid, spec.degree));
  return out;
}

}  // namespace

LoadedSource load_source(const SourceSpec& spec) {
  if (spec.iso && !std::isfinite(*spec.iso)) throw Error("the isovalue is not finite");
  const bool has_file = !spec.path.empty(), has_polynomial = !spec.polynomial.empty();
  if (has_file == has_polynomial)
    throw Error("give exactly one source: a file, or --polynomial EXPR --box ...");
  if (has_polynomial) {
    if (!spec.box)
      throw Error("a polynomial source needs a box (--box XMIN XMAX YMIN YMAX ZMIN ZMAX)");
    LoadedSource out;
    out.surface.field = std::make_shared<BSplineField>(
        make_polynomial_field(parse_polynomial(spec.polynomial), *spec.box));
    out.surface.iso = spec.iso.value_or(0.0);
    out.surface.interior = spec.interior.value_or(Interior::Below);
    out.kind = "polynomial";
    return out;
  }
  if (!std::filesystem::exists(spec.path)) throw Error(spec.path + ": no such file");
  if (std::filesystem::is_directory(spec.path)) throw Error(spec.path + ": is a folder");
  const std::string type = file_type(spec.path);
  if (type == ".rbs") {
    BSplineModel model = read_bspline_model(spec.path);
    LoadedSource out;
    out.surface.field = std::make_shared<BSplineField>(std::move(model.field));
    out.surface.iso = spec.iso.value_or(0.0);
    out.surface.interior = spec.interior.value_or(model.interior.value_or(Interior::Below));
    out.kind = "bspline-model";
    return out;
  }
  if (type == ".vdb") return load_vdb(spec.path, spec);
  if (type == ".nrrd" || type == ".nhdr") return volume_source(read_nrrd(spec.path), spec, "nrrd");
  if (type == ".nii" || type == ".nii.gz")
    return volume_source(read_nifti(spec.path), spec, "nifti");
  if (type == ".raw") return volume_source(read_raw(spec.path, spec.raw), spec, "raw");
  if (type == ".xyz") return points_to_surface(read_point_file(spec.path), spec);
  if (type == ".obj" || type == ".ply" || type == ".off" || type == ".stl") {
    TriangleMesh mesh = read_mesh_file(spec.path);
    if (mesh.faces.empty() && type == ".ply")
      return points_to_surface(read_point_file(spec.path), spec);
    return mesh_to_surface(mesh, spec);
  }
  throw Error(spec.path + ": unsupported file type '" + type +
              "' (supported: .rbs .vdb .nrrd .nhdr .nii .nii.gz .raw .obj .ply .off .stl .xyz)");
}

}  // namespace ridges
