// The mesh fit's solver alone (fit/spline_fit.hpp), on an ellipsoid x^2/9 + y^2/4 + z^2 = 1
// sampled at the knot spacing, three knots per feature scale, as mesh_field lays it out:
//   build/bin/bench_spline_fit [samples, 85000] [samples per knot cell of the surface, 6.4]
//                              [repeats, 5]
// (the defaults are the camel's last fit: 85,637 samples, 213,979 free coefficients)
// Runs a fixed number of conjugate-gradient iterations (tolerance 0) and prints the median time
// per iteration and the fit's offsets (to see that a faster kernel gives the same field).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <vector>

#include "ridges/fit/spline_fit.hpp"

using namespace ridges;

int main(int argc, char** argv) {
  const double samples_wanted = argc > 1 ? std::atof(argv[1]) : 85000;
  const double density = argc > 2 ? std::atof(argv[2]) : 6.4;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 5;
  const Vec3 axes{3, 2, 1};
  const double area = 48.88;  // of this ellipsoid
  const double h = std::sqrt(density * area / samples_wanted);

  // Samples: a Fibonacci lattice on the sphere, mapped onto the ellipsoid (normals exact).
  std::vector<FitSample> samples(static_cast<std::size_t>(samples_wanted));
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double z = 1 - (2 * i + 1.0) / samples.size(), r = std::sqrt(1 - z * z);
    const double a = i * std::numbers::pi * (3 - std::sqrt(5.0));
    const Vec3 s{r * std::cos(a), r * std::sin(a), z};
    samples[i].position = {axes.x * s.x, axes.y * s.y, axes.z * s.z};
    samples[i].normal = normalized(Vec3{s.x / axes.x, s.y / axes.y, s.z / axes.z});
    samples[i].weight = h * h / density;
  }

  // Coefficients: a first-order signed distance, free within the band mesh_field uses.
  FitGrid start;
  start.degree = 5;
  start.spacing = h;
  const int pad = start.degree + 4;
  for (int a = 0; a < 3; ++a) start.size[a] = static_cast<int>(2 * axes[a] / h) + 2 * pad;
  start.origin = {-axes.x - pad * h, -axes.y - pad * h, -axes.z - pad * h};
  const std::size_t count = static_cast<std::size_t>(start.size[0]) * start.size[1] * start.size[2];
  start.values.resize(count);
  start.free.resize(count);
  std::size_t free = 0;
  for (int k = 0; k < start.size[2]; ++k)
    for (int j = 0; j < start.size[1]; ++j)
      for (int i = 0; i < start.size[0]; ++i) {
        const Vec3 p = start.origin + h * Vec3{double(i), double(j), double(k)};
        const Vec3 q{p.x / axes.x, p.y / axes.y, p.z / axes.z};
        const Vec3 g{2 * q.x / axes.x, 2 * q.y / axes.y, 2 * q.z / axes.z};
        const double d = (dot(q, q) - 1) / std::max(norm(g), 1e-12);
        const std::size_t at =
            i + start.size[0] * (j + static_cast<std::size_t>(start.size[1]) * k);
        start.values[at] = d;
        start.free[at] = std::abs(d) < (start.degree + 3) * h;
        free += start.free[at];
      }

  SplineFitOptions options;
  options.feature_scale = 3 * h;
  options.tolerance = 0;
  std::vector<double> per_iteration;
  SplineFitReport report;
  for (int r = 0; r < repeats; ++r) {
    FitGrid grid = start;
    const auto t0 = std::chrono::steady_clock::now();
    report = fit_spline(grid, samples, options);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    per_iteration.push_back(1e3 * s / std::max(report.iterations, 1));
  }
  std::sort(per_iteration.begin(), per_iteration.end());
  std::printf(
      "%zu samples, %zu free of %zu coefficients, %d iterations: %.2f ms per iteration "
      "(median of %d; whole fit incl. setup)\n",
      samples.size(), free, count, report.iterations, per_iteration[per_iteration.size() / 2],
      repeats);
  std::printf("relative residual %.6g, rms offset %.6g, max offset %.6g (units of h: %.4g)\n",
              report.relative_residual, report.rms_offset, report.max_offset,
              report.rms_offset / h);
}
