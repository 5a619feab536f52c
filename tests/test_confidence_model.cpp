// The confidence model (extract/confidence.hpp) against what sampling alone does to a fitted
// field: it must not claim more certainty than the spread between fits of one ellipsoid meshed
// from shifted grids (tests/support/sampling_spread.hpp). Measured ratios here (model / spread,
// 50 samples, 12.5 edges per feature): clean 10.9, 8.3, 13.4, 2.5, 3.7 for k1 - k2, phi1, phi2
// and their slopes; with vertex jitter of 0.15 grid spacings 5.3, 4.6, 7.6, 1.20, 2.5. A model
// that averaged the noise more (confidence.hpp's kAveragedSpacings below about 8) fails here.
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
