#include "source_options.hpp"

#include "ridges/error.hpp"

namespace ridges::cli {

void SourceOptions::add_to(CLI::App& command) {
  command.add_option("SOURCE", path, "Input file (.rbs volumetric B-spline model)");
  command.add_option("--polynomial", polynomial,
                     "Polynomial in x, y, z, e.g. 'x^4-5*x^2+y^4-5*y^2+z^4-5*z^2+11.8'");
  command.add_option("--box", box, "Box of the polynomial: XMIN XMAX YMIN YMAX ZMIN ZMAX")
      ->expected(6);
  command.add_option("--iso", iso, "Isovalue a of the surface f = a")->capture_default_str();
  command
      .add_option("--interior", interior,
                  "Interior side: below (f < a) or above (f > a); default per source")
      ->check(CLI::IsMember({"below", "above"}));
}

SourceSpec SourceOptions::spec() const {
  SourceSpec s;
  s.path = path;
  s.polynomial = polynomial;
  if (!box.empty()) {
    s.box = Box{{box[0], box[2], box[4]}, {box[1], box[3], box[5]}};
    if (polynomial.empty()) throw Error("--box only applies to --polynomial");
  }
  s.iso = iso;
  if (interior == "below") s.interior = Interior::Below;
  if (interior == "above") s.interior = Interior::Above;
  return s;
}

}  // namespace ridges::cli
