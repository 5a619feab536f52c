// A distance field's narrow band refitted to oriented surface samples (fit/spline_fit.hpp): the
// field for meshes, whose isosurface stays on the input and carries no facets.
#pragma once

#include <functional>

#include <openvdb/openvdb.h>

#include <string>
#include <vector>

#include "mesh_grids.hpp"
#include "ridges/fit/spline_fit.hpp"
#include "ridges/fit/winding_number.hpp"
#include "ridges/readers/load_source.hpp"
#include "ridges/readers/source_defaults.hpp"
#include "ridges/run_control.hpp"

namespace ridges {

struct FittedField {
  std::shared_ptr<BSplineField> field;  // in world coordinates (no transform)
  SplineFitReport report;
  std::size_t samples = 0;
};

// `level_set`: signed distances (interior below 0) on a linear transform of uniform voxels whose
// narrow band covers every sample by more than the degree. The samples' normals are turned to
// point up the level set's gradient. With `winding` (open meshes), `level_set` is an unsigned
// distance and the generalised winding number gives its sign, everywhere in the fit's box (also
// where it closes the holes), and so also for the normals. `give_up` as SplineFitOptions's (a
// caller that retries finer stops a straying fit early). ridges::Cancelled through `control`.
FittedField fit_level_set(const openvdb::FloatGrid& level_set, std::vector<FitSample> samples,
                          double feature_scale, int degree, const RunControl& control,
                          const WindingNumber* winding = nullptr,
                          std::function<bool(const SplineFitReport&)> give_up = {});

// A fit `fit_at(scales, control, give_up)` at `scales`, then, while it strays and the scale is
// the default (no --scale, no --resolution) and above `finest`, at half the feature scale: it
// strays when it lost parts (thin legs, fingers, ears: more than kLostShare of the samples'
// weight far from it) or detail (rms offset above kDetailRatio times `noise`). A fit that will
// be retried gives up early (SplineFitOptions::give_up) when it strays by the margins below.
// `scales` ends as the last fit's; `size` is the model's (mesh_grids.hpp).
//
// The margins, measured against the converged fits on the shared meshes and the kitten cloud
// (SplineFitOptions::give_up_checks: after kEarlyCheck and kLateCheck iterations):
// - After 20, the fits that went on to stray had rms offsets 1-4 % above their converged ones,
//   at 1.14-1.46 times the limit (fandisk, moai, Max Planck, armadillo; 74-80 iterations each,
//   wasted with a margin of 2); those that did not were at most 0.77 times the limit (bunny)
//   and dropped by up to a third after it (the camel's last fit, still pulling in its legs).
//   The lost share falls tenfold after it on the camel (1.1e-3 to 1.2e-4): margin 2.
// - After 5, straying fits were 1.9-24 times the detail limit (Max Planck's 1.9 is caught at
//   20), continuing ones at most 0.98 (Max Planck's last fit); continuing fits had lost shares
//   up to 1.85 times the limit.
inline constexpr int kEarlyCheck = 5, kLateCheck = 20;
inline constexpr double kEarlyDetailMargin = 2, kEarlyLostMargin = 4;
inline constexpr double kLateDetailMargin = 1.1, kLateLostMargin = 2;
FittedField fit_halving(
    MeshScales& scales, const MeshScales& finest, const SourceSpec& spec, double size, double noise,
    const RunControl& control,
    const std::function<FittedField(const MeshScales&, const RunControl&,
                                    std::function<bool(const SplineFitReport&)>)>& fit_at);

// Three significant digits, as notices print their figures.
std::string notice_number(double v);

// A fitted field as a source of `kind` (Mesh or Points): iso and interior from the spec or the
// kind's defaults, the feature scale and noise it was made for, and a notice when the fit lost
// parts. `lost` says what lies far from the field ("the mesh lies"), `remedy` what to do.
LoadedSource fitted_source(const FittedField& fit, const SourceSpec& spec, SourceKind kind,
                           double feature_scale, double noise, const std::string& lost,
                           const std::string& remedy);

}  // namespace ridges
