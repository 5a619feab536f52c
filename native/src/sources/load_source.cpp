#include "ridges/sources/load_source.hpp"

#include <cmath>
#include <filesystem>

#include "ridges/error.hpp"
#include "ridges/sources/bspline_model_file.hpp"
#include "ridges/sources/polynomial_field.hpp"

namespace ridges {

namespace {
std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}
}  // namespace

LoadedSource load_source(const SourceSpec& spec) {
  if (!std::isfinite(spec.iso)) throw Error("the isovalue is not finite");
  const bool has_file = !spec.path.empty(), has_polynomial = !spec.polynomial.empty();
  if (has_file == has_polynomial)
    throw Error("give exactly one source: a file, or --polynomial EXPR --box ...");
  LoadedSource out;
  out.surface.iso = spec.iso;
  if (has_polynomial) {
    if (!spec.box)
      throw Error("a polynomial source needs a box (--box XMIN XMAX YMIN YMAX ZMIN ZMAX)");
    out.surface.field = std::make_shared<BSplineField>(
        make_polynomial_field(parse_polynomial(spec.polynomial), *spec.box));
    out.surface.interior = spec.interior.value_or(Interior::Below);
    out.kind = "polynomial";
    return out;
  }
  if (!std::filesystem::exists(spec.path)) throw Error(spec.path + ": no such file");
  const std::string ext = lower_extension(spec.path);
  if (ext == ".rbs") {
    BSplineModel model = read_bspline_model(spec.path);
    out.surface.field = std::make_shared<BSplineField>(std::move(model.field));
    out.surface.interior = spec.interior.value_or(model.interior.value_or(Interior::Below));
    out.kind = "bspline-model";
    return out;
  }
  throw Error(spec.path + ": unsupported file type '" + ext +
              "' (supported: .rbs volumetric B-spline models)");
}

}  // namespace ridges
