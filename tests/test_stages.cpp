// Each extraction stage on its own, against closed forms: the stages are the API, so each is
// tested without the others (the pipeline as a whole: test_extraction.cpp).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <random>

#include "ridges/extract/classification.hpp"
#include "ridges/extract/seeds.hpp"
#include "ridges/extract/surface_cells.hpp"
#include "ridges/extract/surface_extent.hpp"
#include "ridges/extract/tracing.hpp"
#include "ridges/extract/umbilics.hpp"
#include "ridges/field/dense_grid.hpp"
#include "ridges/run_control.hpp"
#include "support/gathered_coefficients.hpp"
#include "support/geometry_support.hpp"

namespace ridges {
namespace {

// x^2/9 + y^2/4 + z^2 = 1 (DESIGN.md section 4): umbilics at (+-a s, 0, +-c t).
constexpr double kA = 3, kB = 2, kC = 1;
const Box kBox{{-3.3, -2.2, -1.1}, {3.3, 2.2, 1.1}};

Surface ellipsoid() {
  return test::polynomial_surface("x^2/9+y^2/4+z^2-1", kBox);
}

std::vector<Vec3> closed_form_umbilics() {
  const double x = kA * std::sqrt((kA * kA - kB * kB) / (kA * kA - kC * kC));
  const double z = kC * std::sqrt((kB * kB - kC * kC) / (kA * kA - kC * kC));
  return {{x, 0, z}, {x, 0, -z}, {-x, 0, z}, {-x, 0, -z}};
}

TraceSettings ellipsoid_trace() {
  TraceSettings t;
  t.diagonal = kBox.diagonal();
  t.max_step = t.diagonal / 150;
  t.min_step = 1e-4 * t.max_step;
  t.umbilic_radius = 2 * t.max_step;
  t.junction_radius = 0.05 * t.max_step;
  return t;
}

TEST(Stages, SurfaceCellsHoldTheSurfaceOnly) {
  const Surface s = ellipsoid();
  const SurfaceCells cells = find_surface_cells(s, RunControl{});
  EXPECT_EQ(cells.total, 1);  // a polynomial is one Bezier patch
  ASSERT_EQ(cells.retained.size(), 1u);
  const Surface outside = test::polynomial_surface("x^2/9+y^2/4+z^2-1", kBox, 100.0);
  EXPECT_THROW(find_surface_cells(outside, RunControl{}), Error);
}

// The ellipsoid sampled on an anisotropic grid, with noise 0.01 (a scan's ridges and umbilics).
DenseGrid noisy_ellipsoid_grid() {
  DenseGrid g;
  g.size = {40, 30, 20};
  g.spacing = {0.17, 0.16, 0.13};
  g.origin = {-3.4, -2.4, -1.3};
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 0.01);
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const double x = g.origin.x + i * g.spacing.x, y = g.origin.y + j * g.spacing.y,
                     z = g.origin.z + k * g.spacing.z;
        g.values.push_back(x * x / 9 + y * y / 4 + z * z - 1 + noise(rng));
      }
  return g;
}

// A dense store's cells come from running block bounds (one pass over the array); any other
// store gathers each block. Both keep the same cells, in the same order, on a noisy volume of
// the ellipsoid (a wrapper hides the dense array, so the second run takes the gather path).
TEST(Stages, DenseBlockBoundsKeepTheCellsGatheringKeeps) {
  const DenseGrid g = noisy_ellipsoid_grid();
  for (int degree : {3, 4, 5}) {
    auto dense = std::make_shared<DenseCoefficients>(g.size, g.values);
    Surface a{
        std::make_shared<BSplineField>(make_uniform_field(dense, g.spacing, g.origin, degree))};
    Surface b{std::make_shared<BSplineField>(make_uniform_field(
        std::make_shared<test::GatheredCoefficients>(dense), g.spacing, g.origin, degree))};
    const SurfaceCells ca = find_surface_cells(a, RunControl{}),
                       cb = find_surface_cells(b, RunControl{});
    EXPECT_GT(ca.retained.size(), 100u);
    EXPECT_EQ(ca.retained, cb.retained) << "degree " << degree;
    EXPECT_EQ(ca.field_min, cb.field_min);
    EXPECT_EQ(ca.field_max, cb.field_max);
  }
}

// The extent holds the ellipsoid's bounding box [-3,3]x[-2,2]x[-1,1] and hugs it (to a finest
// sub-box: 0.36 wide in the 370-wide box), wherever the box around it lies.
TEST(Stages, SurfaceExtentHoldsAndHugsTheEllipsoid) {
  for (const Box& box : {kBox, Box{{-40, -300, -7}, {330, 22, 110}}}) {
    const Surface s = test::polynomial_surface("x^2/9+y^2/4+z^2-1", box);
    const Box e = surface_extent(s, find_surface_cells(s, RunControl{}));
    const Vec3 half{kA, kB, kC};
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(e.lo[a], -half[a]);
      EXPECT_GE(e.hi[a], half[a]);
      EXPECT_GT(e.lo[a], -half[a] - 0.5) << "axis " << a;
      EXPECT_LT(e.hi[a], half[a] + 0.5) << "axis " << a;
    }
  }
}

TEST(Stages, SeedsBracketTheEllipsoidsUmbilics) {
  const Surface s = ellipsoid();
  const SurfaceCells cells = find_surface_cells(s, RunControl{});
  SeedOptions o;
  o.diagonal = kBox.diagonal();
  o.spacing = o.diagonal / 96;
  const SeedSet seeds = find_seeds(s, cells, o, RunControl{});
  EXPECT_GT(seeds.surface_samples, 1000);
  EXPECT_FALSE(seeds.crossings.empty());
  for (const Vec3& u : closed_form_umbilics()) {
    double nearest = INFINITY;
    for (const Vec3& c : seeds.umbilics) nearest = std::min(nearest, norm(c - u));
    EXPECT_LT(nearest, 1e-6) << "umbilic (" << u.x << ", " << u.y << ", " << u.z << ")";
  }
}

// Cells sampled in blocks share the samples on their common edges and give the seeds each cell
// gives on its own, in the same order: on a noisy ellipsoid volume, one sub-cell per cell and
// eight (seed spacings 0.2 and 0.07 against cells 0.17 x 0.16 x 0.13), with an extent that cuts
// the cells at x > 1 (those are sampled cell by cell either way).
bool same(Vec3 a, Vec3 b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}

TEST(Stages, SeedsOfCellBlocksAreThoseOfEachCellOnItsOwn) {
  const DenseGrid g = noisy_ellipsoid_grid();
  Surface s{std::make_shared<BSplineField>(make_uniform_field(
      std::make_shared<DenseCoefficients>(g.size, g.values), g.spacing, g.origin, 5))};
  const SurfaceCells cells = find_surface_cells(s, RunControl{});
  for (double spacing : {0.2, 0.07})
    for (bool cut : {false, true}) {
      SeedOptions o;
      o.diagonal = kBox.diagonal();
      o.spacing = spacing;
      if (cut) o.extent = Box{{-4, -3, -2}, {1, 3, 2}};
      o.block_cells = 1;
      const SeedSet single = find_seeds(s, cells, o, RunControl{});
      o.block_cells = 8;
      const SeedSet blocks = find_seeds(s, cells, o, RunControl{});
      SCOPED_TRACE("spacing " + std::to_string(spacing) + (cut ? ", cut" : ""));
      EXPECT_GT(single.crossings.size(), 1000u);
      EXPECT_GT(single.critical_points.size(), 10u);
      EXPECT_GT(single.umbilics.size(), 4u);
      EXPECT_EQ(blocks.sub_cells, single.sub_cells);
      // Every crossed edge but those on a block's faces is shared by four cells.
      EXPECT_LT(blocks.surface_samples, 0.6 * single.surface_samples);
      ASSERT_EQ(blocks.crossings.size(), single.crossings.size());
      for (std::size_t i = 0; i < single.crossings.size(); ++i) {
        const CrossingSeed &a = single.crossings[i], &b = blocks.crossings[i];
        EXPECT_TRUE(a.curvature == b.curvature && same(a.a, b.a) && same(a.b, b.b) &&
                    same(a.orient, b.orient) && a.phi_a == b.phi_a && a.phi_b == b.phi_b)
            << "crossing " << i;
      }
      ASSERT_EQ(blocks.critical_points.size(), single.critical_points.size());
      for (std::size_t i = 0; i < single.critical_points.size(); ++i)
        EXPECT_TRUE(same(single.critical_points[i].position, blocks.critical_points[i].position) &&
                    single.critical_points[i].curvature == blocks.critical_points[i].curvature);
      ASSERT_EQ(blocks.umbilics.size(), single.umbilics.size());
      for (std::size_t i = 0; i < single.umbilics.size(); ++i)
        EXPECT_TRUE(same(single.umbilics[i], blocks.umbilics[i])) << "umbilic " << i;
    }
}

TEST(Stages, UmbilicStageAloneFindsTheFourLemons) {
  const Surface s = ellipsoid();
  // Candidates near the closed form, each found twice (as from two loops): merged, refined by
  // classification, each with the two halves of its one ridge (a max and a min side).
  std::vector<Vec3> candidates;
  for (const Vec3& u : closed_form_umbilics()) {
    candidates.push_back(u);
    candidates.push_back(u + Vec3{1e-9, 0, 0});
  }
  UmbilicOptions o;
  o.merge_radius = 1e-7 * kBox.diagonal();
  o.trace = ellipsoid_trace();
  o.radius = o.trace.umbilic_radius;
  const UmbilicStageResult r = find_umbilics(s, candidates, o, RunControl{});
  ASSERT_EQ(r.umbilics.size(), 4u);
  for (const Umbilic& u : r.umbilics) {
    EXPECT_EQ(u.kind, UmbilicKind::Lemon);
    EXPECT_DOUBLE_EQ(u.index, 0.5);
    EXPECT_EQ(u.ridges, 1);
    EXPECT_NEAR(u.k, kA * kC / (kB * kB * kB), 1e-6);
  }
  ASSERT_EQ(r.rays.size(), 8u);
  int max_rays = 0;
  for (const UmbilicRaySeed& ray : r.rays) {
    max_rays += ray.curvature == Curvature::Max;
    EXPECT_LT(std::abs(ray.jet.position.y), 1e-6);  // on the ellipse in y = 0
    EXPECT_LT(std::abs(ray.direction.y), 1e-3);
  }
  EXPECT_EQ(max_rays, 4);
}

TEST(Stages, TracingStageAloneClosesTheEquatorFromOneSeed) {
  const Surface s = ellipsoid();
  SeedSet seeds;
  seeds.critical_points.push_back({Curvature::Max, Vec3{0.05, 1.99, 0.01}});
  TracingOptions o;
  o.trace = ellipsoid_trace();
  o.curvature[1] = false;
  o.seed_spacing = kBox.diagonal() / 96;
  const TracingResult r = trace_ridges(s, seeds, UmbilicStageResult{}, o, RunControl{});
  ASSERT_EQ(r.ridges[0].size(), 1u);
  EXPECT_TRUE(r.ridges[1].empty());
  const Ridge& ridge = r.ridges[0][0];
  EXPECT_TRUE(ridge.closed);
  EXPECT_EQ(ridge.ends[0], EndReason::Closed);
  double length = 0;
  for (std::size_t i = 0; i < ridge.points.size(); ++i) {
    EXPECT_LT(std::abs(ridge.points[i].z), 1e-6);
    if (i) length += norm(ridge.points[i] - ridge.points[i - 1]);
  }
  // The perimeter of the ellipse with semi-axes 3 and 2, by the midpoint rule on 10^5 arcs.
  double perimeter = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * (i + 0.5) / n;
    perimeter += std::hypot(kA * std::sin(t), kB * std::cos(t)) * 2 * M_PI / n;
  }
  EXPECT_NEAR(length, perimeter, 1e-4 * perimeter);
  ASSERT_EQ(ridge.P.size(), ridge.points.size());
}

TEST(Stages, ClassificationFollowsDesignSection2) {
  // A straight max ridge of length 2 along x with k1 = 1: P < 0 and |k1| > |k2| is a crest,
  // P < 0 and |k1| < |k2| elliptic, P >= 0 hyperbolic; an umbilic end takes its neighbour's.
  Ridge r;
  r.curvature = Curvature::Max;
  r.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  r.k1 = {1, 1, 1};
  r.k2 = {0.5, -3, 1};  // the last point is an umbilic (k1 = k2)
  r.P = {-1, -1, 2};
  std::vector<Ridge> ridges{r};
  classify_ridges(ridges, 10.0);
  const Ridge& c = ridges[0];
  EXPECT_EQ(c.point_class[0], PointClass::Crest);
  EXPECT_EQ(c.point_class[1], PointClass::Elliptic);
  EXPECT_EQ(c.point_class[2], PointClass::Elliptic);  // from its neighbour
  EXPECT_DOUBLE_EQ(c.length, 2);
  EXPECT_DOUBLE_EQ(c.strength, 2);  // integral of |k1| ds
  // |P / (k1 - k2)| = 2 and 0.25, the umbilic's taken from its neighbour; times diagonal^2.
  EXPECT_DOUBLE_EQ(c.sharpness, (0.5 * (2 + 0.25) + 0.25) * 100);
  EXPECT_EQ(classify_point(-1, 0.5, -1), PointClass::Crest);  // |k| decides, not its sign
  EXPECT_EQ(classify_point(0.2, -0.5, -1), PointClass::Elliptic);
  EXPECT_EQ(classify_point(0.2, -0.5, 0), PointClass::Hyperbolic);
}

TEST(Stages, RunControlMapsPartsAndCancels) {
  std::atomic<bool> cancel{false};
  double last = -1;
  std::string stage;
  const RunControl control(&cancel, [&](const char* s, double f) {
    stage = s;
    last = f;
  });
  const RunControl part = control.part(0.2, 0.6).part(0.5, 1.0);
  part.report("x", 0.5);
  EXPECT_DOUBLE_EQ(last, 0.5);  // 0.2 + 0.4 * (0.5 + 0.5 * 0.5)
  EXPECT_EQ(stage, "x");
  EXPECT_NO_THROW(part.check());
  cancel = true;
  EXPECT_TRUE(part.cancelled());
  EXPECT_THROW(part.check(), Cancelled);
  EXPECT_THROW(find_surface_cells(ellipsoid(), part), Cancelled);
  EXPECT_NO_THROW(RunControl{}.report("nobody listens", 1));
}

}  // namespace
}  // namespace ridges
