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

}  // namespace
}  // namespace ridges
