// The confidence model (extract/confidence.hpp) against what sampling alone does to a fitted
// field: it must not claim more certainty than the spread between fits of one ellipsoid meshed
// from shifted grids (tests/support/sampling_spread.hpp), over all points and over the quarter
// where the slope's own curvature is largest. Measured ratios here (model / spread, 50 samples,
// 12.5 edges per feature, 3 fits, 200 points): clean 10.9, 8.4, 13.5, 3.8, 3.8 for k1 - k2,
// phi1, phi2 and their slopes, 3.6 and 3.9 for the slopes where k1, k2 are largest; with vertex
// jitter of 0.15 grid spacings 5.3, 4.6, 7.6, 1.87, 2.6, 1.63, 1.91. Without the curvature term
// (kSlopeNoiseCurvature 0) phi1's slope with jitter was 1.20 overall but 0.73 where k1 is
// largest. A model that averaged the noise more (kAveragedSpacings below about 8) fails here.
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
    for (int w = 0; w < 2; ++w)
      EXPECT_GE(f.curved_model[w], f.curved_measured[w])
          << names[3 + w] << " where k" << w + 1 << " is largest, jitter " << jitter;
  }
}
