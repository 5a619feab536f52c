#include "ridges/run/settings.hpp"

#include <cmath>
#include <sstream>

#include "ridges/error.hpp"
#include "ridges/field/bspline_field.hpp"

namespace ridges {

const std::vector<SettingRange>& setting_ranges() {
  static const std::vector<SettingRange> table = {
      // Sources.
      {"scale", 0, INFINITY, true, true},       // feature scale, model units
      {"resolution", 8, 4096, false, true},     // voxels along a mesh's longest side
      {"smoothing", -1, 20},                    // Gaussian passes; -1: the kind's default
      {"degree", kMinFieldDegree, kMaxDegree},  // B-spline degree of grid sources
      // GB a source may plan for (0: 80 % of RAM); the CLI's and SourceSpec's, not in
      // ridges_params (the C ABI takes the default).
      {"max_memory", 0, INFINITY, true, true},
      // Extraction. Lengths are fractions of the domain diagonal; below these bounds a run
      // either cannot meet its tolerance (rounding) or has no bound on its work.
      {"tolerance", 1e-10, 0.1},
      {"max_step", 1e-5, 1, false, true},
      {"max_turn", 0, 1, true},
      {"seed_spacing", 1e-4, 1, false, true},
      {"min_length", 0, INFINITY},
      {"min_strength", 0, INFINITY},
      {"flat_curvature", 0, INFINITY},
      {"threads", 0, 1024},
      {"max_points_per_ridge", 2, 1e9},
      {"min_confidence", 0, 1},
      {"ending_umbilic_confidence", 0, 1},
      {"seed_confidence", -1, 1},
      {"noise", 0, INFINITY},
      {"feature_scale", 0, INFINITY},
      {"slope_noise", 0, INFINITY},
      {"sample_spacing", 0, INFINITY},
  };
  return table;
}

std::optional<SettingRange> setting_range(const std::string& name) {
  for (const SettingRange& r : setting_ranges())
    if (name == r.name) return r;
  return std::nullopt;
}

namespace {

void check(const char* name, double value) {
  const SettingRange r = *setting_range(name);
  const bool ok = (r.zero_is_automatic && value == 0) ||
                  (r.open ? (value > r.lo && value < r.hi) : (value >= r.lo && value <= r.hi));
  if (ok) return;
  std::ostringstream msg;
  msg << name << " = " << value << " is out of range " << (r.open ? "(" : "[") << r.lo << ", "
      << r.hi << (r.open ? ")" : "]") << (r.zero_is_automatic ? " (or 0: automatic)" : "");
  throw Error(msg.str());
}

}  // namespace

void validate_source_spec(const SourceSpec& s) {
  check("scale", s.scale);
  check("resolution", s.resolution);
  check("smoothing", s.smoothing);
  check("degree", s.degree);
  check("max_memory", s.max_memory);
  if (s.iso && !std::isfinite(*s.iso)) throw Error("the isovalue is not finite");
}

void validate_extraction_options(const ExtractionOptions& o) {
  check("tolerance", o.tolerance);
  check("max_step", o.max_step);
  check("max_turn", o.max_turn);
  check("seed_spacing", o.seed_spacing);
  check("min_length", o.min_length);
  check("min_strength", o.min_strength);
  check("flat_curvature", o.flat_curvature);
  check("threads", o.threads);
  check("max_points_per_ridge", o.max_points_per_ridge);
  check("min_confidence", o.min_confidence);
  check("ending_umbilic_confidence", o.ending_umbilic_confidence);
  check("seed_confidence", o.seed_confidence);
  check("noise", o.noise);
  check("feature_scale", o.feature_scale);
  check("slope_noise", o.slope_noise);
  check("sample_spacing", o.sample_spacing);
  if (!o.max_ridges && !o.min_ridges) throw Error("no curvature selected (max, min or both)");
}

}  // namespace ridges
