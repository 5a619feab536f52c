// The default feature scale's search (native/src/readers/fitted_field.hpp, fit_halving) with a
// stand-in fit whose rms offset is a known power of the scale: which scales it tries.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "readers/fitted_field.hpp"

namespace ridges {
namespace {

// The scales fit_halving asks for, from `start` down to at most `finest`, when a fit at scale L
// lies kDetailRatio * noise * (L / pass)^2 from the samples (it strays above `pass`).
std::vector<double> scales_tried(double start, double finest, double pass) {
  const double size = 100, noise = 1e-3;
  MeshScales scales{start, knot_spacing(start, size)};
  const MeshScales floor{finest, knot_spacing(finest, size)};
  std::vector<double> tried;
  fit_halving(
      scales, floor, SourceSpec{}, size, noise, RunControl{},
      [&](const MeshScales& s, const RunControl&, std::function<bool(const SplineFitReport&)>) {
        tried.push_back(s.feature);
        FittedField f;
        f.report.rms_offset = kDetailRatio * noise * std::pow(s.feature / pass, 2);
        return f;
      });
  EXPECT_EQ(scales.feature, tried.back());
  return tried;
}

TEST(FitHalving, QuartersTheScaleOnlyWhenHalfOfItWouldStrayToo) {
  // 25 times the limit at 16: half the scale would still be 6.25 times; a quarter is 1.6 times,
  // then half of that passes.
  EXPECT_EQ(scales_tried(16, 1, 3.2), (std::vector<double>{16, 4, 2}));
  // 3.2 times the limit: half the scale passes.
  EXPECT_EQ(scales_tried(16, 1, 9), (std::vector<double>{16, 8}));
  // Just above kQuarterRatio (8.4 times): a quarter, since half would be 2.1 times the limit.
  EXPECT_EQ(scales_tried(16, 1, 16 / std::sqrt(8.4)), (std::vector<double>{16, 4}));
  // Just below (7.8 times): half, then half again.
  EXPECT_EQ(scales_tried(16, 1, 16 / std::sqrt(7.8)), (std::vector<double>{16, 8, 4}));
  // Never below the finest scale, which it keeps even though it still strays there.
  EXPECT_EQ(scales_tried(16, 3, 0.5), (std::vector<double>{16, 4, 3}));
}

// Where the clamp cut the noise's scale (MeshScales::wider) and the first fit holds, the
// noise's scale is fitted too and kept only if it holds as well; a first fit that strays goes
// down the halving ladder as before, and nothing is widened where halving is not possible.
TEST(FitHalving, WidensToTheNoisesScaleOnlyAfterAFirstFitThatHolds) {
  const double size = 100, noise = 1e-3;
  const auto tried = [&](double start, double wider, double finest, double pass) {
    MeshScales scales{start, knot_spacing(start, size)};
    scales.wider = wider;
    std::vector<double> out;
    fit_halving(
        scales, MeshScales{finest, knot_spacing(finest, size)}, SourceSpec{}, size, noise,
        RunControl{},
        [&](const MeshScales& s, const RunControl&, std::function<bool(const SplineFitReport&)>) {
          out.push_back(s.feature);
          FittedField f;
          f.report.rms_offset = kDetailRatio * noise * std::pow(s.feature / pass, 2);
          return f;
        });
    out.push_back(scales.feature);  // the accepted one, last
    return out;
  };
  EXPECT_EQ(tried(16, 20, 1, 30), (std::vector<double>{16, 20, 20}));  // both hold
  EXPECT_EQ(tried(16, 20, 1, 18), (std::vector<double>{16, 20, 16}));  // the wider one strays
  EXPECT_EQ(tried(16, 20, 1, 9), (std::vector<double>{16, 8, 8}));     // the first strays
  EXPECT_EQ(tried(16, 0, 1, 30), (std::vector<double>{16, 16}));       // nothing to widen to
  EXPECT_EQ(tried(16, 20, 16, 30), (std::vector<double>{16, 16}));     // no halving either
}

// Three knots per feature, five where the feature spans at least kFineKnotSpacings sample
// spacings (the knots then stay 3 spacings apart); within the size's bounds.
TEST(FitHalving, KnotsAreFinerOnlyWhereTheEdgesAreMuchFiner) {
  const double size = 100;
  EXPECT_DOUBLE_EQ(knot_spacing(3, size), 1);
  EXPECT_DOUBLE_EQ(knot_spacing(3, size, 0.25), 1);             // 12 spacings per feature
  EXPECT_DOUBLE_EQ(knot_spacing(3, size, 0.2), 0.6);            // 15
  EXPECT_DOUBLE_EQ(knot_spacing(3, size, 0.1), 0.6);            // 30
  EXPECT_DOUBLE_EQ(knot_spacing(0.3, size, 0.01), size / 320);  // the finest the size allows
}

// Where five knots per feature apply, the fits that decide the scale have three and the accepted
// scale is fitted again with five, with nothing to give up on; a scale the user chose (no
// retry) is fitted once, with five.
TEST(FitHalving, DecidesAtThreeKnotsAndRefitsTheAcceptedScaleAtFive) {
  const double size = 100, noise = 1e-3, spacing = 0.1;
  std::vector<MeshScales> tried;
  std::vector<bool> could_give_up;
  const auto fit_at = [&](const MeshScales& s, const RunControl&,
                          std::function<bool(const SplineFitReport&)> g) {
    tried.push_back(s);
    could_give_up.push_back(static_cast<bool>(g));
    FittedField f;
    f.report.rms_offset = (s.feature > 4 ? 4 : 0.5) * kDetailRatio * noise;  // strays above 4
    return f;
  };
  MeshScales scales{8, knot_spacing(8, size), spacing};
  const MeshScales floor{0.3, knot_spacing(0.3, size), spacing};
  fit_halving(scales, floor, SourceSpec{}, size, noise, RunControl{}, fit_at);
  ASSERT_EQ(tried.size(), 3u);
  EXPECT_DOUBLE_EQ(tried[0].voxel, 8.0 / 3);  // strays: half the scale
  EXPECT_DOUBLE_EQ(tried[1].voxel, 4.0 / 3);  // accepted at three knots ...
  EXPECT_DOUBLE_EQ(tried[2].feature, 4);
  EXPECT_DOUBLE_EQ(tried[2].voxel, 4.0 / 5);  // ... and done again at five (40 spacings)
  EXPECT_EQ(could_give_up, (std::vector<bool>{true, true, false}));
  EXPECT_DOUBLE_EQ(scales.voxel, 4.0 / 5);

  tried.clear();
  could_give_up.clear();
  SourceSpec chosen;
  chosen.scale = 2;
  MeshScales user{2, knot_spacing(2, size), spacing};
  fit_halving(user, floor, chosen, size, noise, RunControl{}, fit_at);
  ASSERT_EQ(tried.size(), 1u);
  EXPECT_DOUBLE_EQ(tried[0].voxel, 2.0 / 5);
}

// The give-up test fit_halving hands a fit it may retry finer (fitted_field.hpp's margins):
// after kFirstCheck iterations on detail alone, after kEarlyCheck on either at twice the
// limits, after kLateCheck on either just above them; none for a scale the user chose.
TEST(FitHalving, GivesUpAfterTenIterationsOnDetailAlone) {
  const double size = 100, noise = 1e-3, detail = kDetailRatio * noise;
  std::function<bool(const SplineFitReport&)> give_up;
  const auto fit_at = [&](const MeshScales&, const RunControl&,
                          std::function<bool(const SplineFitReport&)> g) {
    give_up = std::move(g);
    return FittedField{};  // does not stray: one fit
  };
  MeshScales scales{16, knot_spacing(16, size)};
  const MeshScales floor{1, knot_spacing(1, size)};
  fit_halving(scales, floor, SourceSpec{}, size, noise, RunControl{}, fit_at);
  ASSERT_TRUE(give_up);
  const auto report = [](int iterations, double rms, double lost) {
    SplineFitReport r;
    r.iterations = iterations;
    r.rms_offset = rms;
    r.lost_share = lost;
    return r;
  };
  EXPECT_TRUE(give_up(report(kFirstCheck, 3.1 * detail, 0)));
  EXPECT_FALSE(give_up(report(kFirstCheck, 2.9 * detail, 0)));
  EXPECT_FALSE(give_up(report(kFirstCheck, 0, 100 * kLostShare))) << "lost shares: no guide yet";
  EXPECT_TRUE(give_up(report(kEarlyCheck, 2.1 * detail, 0)));
  EXPECT_FALSE(give_up(report(kEarlyCheck, 1.9 * detail, 1.9 * kLostShare)));
  EXPECT_TRUE(give_up(report(kEarlyCheck, 0, 2.1 * kLostShare)));
  EXPECT_TRUE(give_up(report(kLateCheck, 1.06 * detail, 0)));
  EXPECT_FALSE(give_up(report(kLateCheck, 1.04 * detail, 1.4 * kLostShare)));
  EXPECT_TRUE(give_up(report(kLateCheck, 0, 1.6 * kLostShare)));

  SourceSpec chosen;
  chosen.scale = 16;  // --scale: never retried, so never given up
  fit_halving(scales, floor, chosen, size, noise, RunControl{}, fit_at);
  EXPECT_FALSE(give_up);
}

}  // namespace
}  // namespace ridges
