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

// How an open mesh's unsigned distance is signed: inside where its generalised winding number is
// above `level` (1/2 for a mesh with holes, which that level closes; a sheet's own level, near 0
// for a plane, where the level continues it past its boundary: mesh_field.cpp).
struct WindingSign {
  const WindingNumber* number = nullptr;  // null: the level set is signed already
  double level = 0.5;
};

// `level_set`: signed distances (interior below 0) on a linear transform of uniform voxels whose
// narrow band covers every sample by more than the degree. The samples' normals are turned to
// point up the level set's gradient. With `winding.number` (open meshes), `level_set` is an
// unsigned distance and the winding number gives its sign, everywhere in the fit's box (also
// where it closes the holes), and so also for the normals. `give_up` as SplineFitOptions's (a
// caller that retries finer stops a straying fit early). ridges::Cancelled through `control`.
FittedField fit_level_set(const openvdb::FloatGrid& level_set, std::vector<FitSample> samples,
                          double feature_scale, int degree, const RunControl& control,
                          WindingSign winding = {},
                          std::function<bool(const SplineFitReport&)> give_up = {});

// A fit `fit_at(scales, control, give_up)` at `scales`, then, while it strays and the scale is
// the default (no --scale, no --resolution) and above `finest`, at half the feature scale (a
// quarter, see kQuarterRatio): it strays when it lost parts (thin legs, fingers, ears: more
// than kLostShare of the samples' weight far from it) or detail (rms offset above kDetailRatio
// times `noise`). A fit that will be retried gives up early (SplineFitOptions::give_up) when it
// strays by the margins below. A first fit that holds where scales.wider is set (the noise's
// scale past the size/4 clamp) is followed by one at that scale, kept if it holds too.
// The fits that decide the scale have three knots per feature; the accepted one is fitted again
// with five where knot_spacing gives five (scales.spacing). `scales` ends as the last fit's;
// `size` is the model's (mesh_grids.hpp).
//
// The margins, measured against the converged fits on the shared meshes, the kitten cloud,
// Blender's primitives and a 192 x 96 UV sphere scaled to the ellipsoid 3, 2, 1
// (SplineFitOptions::give_up_checks: after kFirstCheck, kEarlyCheck and kLateCheck iterations):
// - After 20, rms offsets were still up to a third above the converged ones (the camel's last
//   fit, pulling in its legs; the UV ellipsoid, from a distance field on knots three times its
//   edges). Only a clear stray stops there (twice either limit).
// - After 30, every fit was within 5 % of its converged rms offset. Those that went on to
//   stray were at 1.11-1.47 times the limit (fandisk, moai, Max Planck, armadillo: each ran
//   74-80 iterations for nothing with the check at 20 alone); those that did not, at most 0.77
//   (bunny). Lost shares of continuing fits were at most 0.64 times their limit.
// (A check after 5 iterations, tried: the UV ellipsoid's accepted fit was 3x the limit there and
// 0.47x at the end.)
// After kFirstCheck (10) iterations (session 18, the same inputs and Blender's cube and Suzanne
// with Subdivision Surface 2): the fits that were accepted were at most 1.52 times the detail limit
// (the UV ellipsoid; others 0.42-1.19), every fit above 2.3 went on to stray, and lost shares
// were no guide yet (4.1 times the limit for the fandisk's accepted fit, 0 at its end). So a
// fit gives up there on detail alone, at kFirstDetailMargin. The quarter rule below then sees
// offsets after 10 iterations for those fits, higher than after 20: the fandisk and Max Planck
// quarter their scale at once where they halved it twice, and every input above ends at the
// same scale with the same JSON, with 10-20 iterations fewer per fit given up.
inline constexpr int kFirstCheck = 10, kEarlyCheck = 20, kLateCheck = 30;
inline constexpr double kFirstDetailMargin = 3;
// A fit whose rms offset is above kQuarterRatio times the detail limit is retried at a quarter
// of its scale, not half: the fit at half the scale would stray too. Measured at give-up (the
// offsets a retry sees; with the checks at 20 and 30, session 17; with the one at 10 the
// largest division was 5.6, the fandisk's), each halving divided the rms offset by 1.9-5.7
// (camel 20.7, 11.0, 2.2 times the limit; screwdriver 11.9, 2.1; bunny 12.5, 2.6;
// armadillo 7.5, 3.8, 1.1; moai 3.6, 1.4; fandisk 3.6, 1.5; Max Planck 3.9, 1.5). With 8, the
// camel, screwdriver, bunny, kitten and Suzanne with Subdivision Surface 2 skip one fit each and
// end at the same scale with the same JSON; the others do not change.
inline constexpr double kQuarterRatio = 8;
inline constexpr double kEarlyDetailMargin = 2, kEarlyLostMargin = 2;
inline constexpr double kLateDetailMargin = 1.05, kLateLostMargin = 1.5;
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
