// The confidence model (extract/confidence.hpp) against what sampling alone does to a fitted
// field: it must not claim more certainty than the spread between fits of one ellipsoid meshed
// from shifted grids (tests/support/sampling_spread.hpp). Measured ratios (model / spread,
// 50 samples): clean 13.7, 10.2, 17.0, 2.9, 5.0 for k1 - k2, phi1, phi2 and their slopes; with
// vertex jitter of 0.15 grid spacings 6.4, 5.1, 9.8, 1.35, 3.0 (bench_confidence_calibration).
#include <gtest/gtest.h>

#include "support/sampling_spread.hpp"

using namespace ridges;

TEST(ConfidenceModel, IsNoSurerThanTheSpreadBetweenSamplings) {
  const char* names[5] = {"k1 - k2", "phi1", "phi2", "slope phi1", "slope phi2"};
  for (double jitter : {0.0, 0.15}) {
    test::SpreadSetup s;
    s.samples = 50;
    s.jitter = jitter;
    s.fits = 3;
    s.points = 200;
    const test::SpreadFigures f = test::sampling_spread(s);
    ASSERT_EQ(f.points, 200);
    for (int q = 0; q < 5; ++q) {
      EXPECT_GT(f.measured[q], 0) << names[q] << ", jitter " << jitter;
      EXPECT_GE(f.model[q], f.measured[q]) << names[q] << ", jitter " << jitter;
    }
  }
}
