// The confidence model against what sampling alone does to a fitted field (confidence.hpp,
// tests/support/sampling_spread.hpp):
//   build/bin/bench_confidence_calibration [samples] [jitter in grid spacings] [--scale L]
//                                          [--fits K] [--points N] [--knots SPREAD]
// Prints, for k1 - k2, phi_i and phi_i's slope across a ridge, the rms spread between fits of
// meshings from shifted grids, the model's prediction, and their ratio (above 1: the model
// errs toward hiding). --knots 0.2: the spread between fits of one meshing on knot grids 20 %
// apart in spacing instead (what the knot lattice puts into the field).
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "support/sampling_spread.hpp"

int main(int argc, char** argv) {
  ridges::test::SpreadSetup s;
  int positional = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--scale") && i + 1 < argc) {
      s.scale = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--fits") && i + 1 < argc) {
      s.fits = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--knots") && i + 1 < argc) {
      s.knots = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--points") && i + 1 < argc) {
      s.points = std::atoi(argv[++i]);
    } else if (positional++ == 0) {
      s.samples = std::atoi(argv[i]);
    } else {
      s.jitter = std::atof(argv[i]);
    }
  }
  if (s.samples < 8 || s.fits < 2 || s.points < 1) return 2;
  const ridges::test::SpreadFigures f = ridges::test::sampling_spread(s);
  std::printf("ellipsoid 3 2 1, %d samples, jitter %.3g spacings, %d %s, %d points\n", s.samples,
              s.jitter, s.fits, s.knots > 0 ? "knot grids" : "meshings", f.points);
  std::printf("feature scale %.4g (%.1f edges), noise %.3g\n", f.feature_scale,
              f.feature_scale / f.spacing, f.noise);
  const char* names[5] = {"k1 - k2", "phi1", "phi2", "slope phi1", "slope phi2"};
  std::printf("%-11s %10s %10s %7s\n", "", "spread", "model", "ratio");
  for (int q = 0; q < 5; ++q)
    std::printf("%-11s %10.3g %10.3g %7.2f\n", names[q], f.measured[q], f.model[q],
                f.model[q] / f.measured[q]);
  for (int w = 0; w < 2; ++w)
    std::printf("%-11s %10.3g %10.3g %7.2f  (the quarter where k%d is largest)\n",
                w ? "slope phi2" : "slope phi1", f.curved_measured[w], f.curved_model[w],
                f.curved_model[w] / f.curved_measured[w], w + 1);
  return 0;
}
