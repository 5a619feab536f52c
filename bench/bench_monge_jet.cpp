// Benchmark: field value + every partial to order 4 + the Monge jet at one surface point, on a
// 128^3 grid field, over 10^6 random surface points, one thread. Prints medians over batches of
// 1000 points (per point), and the spread across batches.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "ridges/field/dense_grid.hpp"
#include "ridges/surface/monge_jet.hpp"
#include "ridges/surface/surface_projection.hpp"

using namespace ridges;
using Clock = std::chrono::steady_clock;

namespace {

double tangle(Vec3 p) {
  return std::pow(p.x, 4) - 5 * p.x * p.x + std::pow(p.y, 4) - 5 * p.y * p.y + std::pow(p.z, 4) -
         5 * p.z * p.z + 11.8;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * (v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  const int n = 128;
  const int points_wanted = argc > 1 ? std::atoi(argv[1]) : 1000000;
  const int batch = 1000;

  // The tangle sampled on 128^3 voxels over [-3.2, 3.2]^3.
  const double h = 6.4 / (n - 1);
  DenseGrid grid{{n, n, n}, {h, h, h}, {-3.2, -3.2, -3.2}, {}};
  grid.values.resize(static_cast<std::size_t>(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        grid.values[i + n * (j + static_cast<std::size_t>(n) * k)] =
            tangle(grid.origin + Vec3{i * h, j * h, k * h});
  const Surface surface{std::make_shared<BSplineField>(make_grid_field(grid)), 0.0,
                        Interior::Below};

  // Random surface points: random starts projected onto the surface.
  const auto t0 = Clock::now();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-2.6, 2.6);
  std::vector<Vec3> points;
  points.reserve(points_wanted);
  while (static_cast<int>(points.size()) < points_wanted) {
    const Vec3 start{u(rng), u(rng), u(rng)};
    if (std::abs(tangle(start)) > 2.0) continue;
    const ProjectionResult r = try_project_to_surface(surface, start);
    if (r.point) points.push_back(*r.point);
  }
  const double setup = std::chrono::duration<double>(Clock::now() - t0).count();

  std::vector<double> per_point_full, per_point_eval;
  double sink = 0;
  for (std::size_t b = 0; b + batch <= points.size(); b += batch) {
    auto s0 = Clock::now();
    for (int i = 0; i < batch; ++i) sink += surface.field->evaluate(points[b + i], 4).d[34];
    auto s1 = Clock::now();
    for (int i = 0; i < batch; ++i) {
      MongeJet m;
      compute_monge_jet(surface.field->evaluate(points[b + i], 4), surface.interior, m);
      sink += m.P1;
    }
    auto s2 = Clock::now();
    per_point_eval.push_back(std::chrono::duration<double, std::micro>(s1 - s0).count() / batch);
    per_point_full.push_back(std::chrono::duration<double, std::micro>(s2 - s1).count() / batch);
  }
  std::printf("bench_monge_jet: %d^3 grid field, degree 5, %zu surface points (%.1f s to make)\n",
              n, points.size(), setup);
  std::printf(
      "  field value + partials to order 4:      median %.3f us/point (p10 %.3f, p90 %.3f)\n",
      percentile(per_point_eval, 0.5), percentile(per_point_eval, 0.1),
      percentile(per_point_eval, 0.9));
  std::printf(
      "  + Monge jet (k, t, b, c, phi, P):       median %.3f us/point (p10 %.3f, p90 %.3f)\n",
      percentile(per_point_full, 0.5), percentile(per_point_full, 0.1),
      percentile(per_point_full, 0.9));
  std::printf("  target: under 2 us/point on one core   (checksum %.3g)\n", sink);
  return 0;
}
