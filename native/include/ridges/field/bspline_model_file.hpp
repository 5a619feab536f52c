// Reading and writing volumetric B-spline models (".rbs", text). The format, line by line
// ('#' starts a comment, blank lines are ignored):
//   ridges-bspline 1
//   degree PX PY PZ
//   interior below|above            (optional; the side f < a or f > a; default below)
//   knots x T0 T1 ...               (NX + PX + 1 non-decreasing, clamped knots)
//   knots y ...
//   knots z ...
//   coefficients NX NY NZ
//   C ... (NX*NY*NZ numbers, x fastest, any number per line)
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

#include "ridges/field/bspline_field.hpp"
#include "ridges/surface/surface.hpp"

namespace ridges {

struct BSplineModel {
  BSplineField field;
  std::optional<Interior> interior;  // set when the file says
};

// Throw ridges::Error naming the file and line of the first problem.
BSplineModel read_bspline_model(const std::string& path);
BSplineModel parse_bspline_model(std::istream& in, const std::string& name);

void write_bspline_model(std::ostream& out, const BSplineField& field,
                         std::optional<Interior> interior = std::nullopt);

}  // namespace ridges
