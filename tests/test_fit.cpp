// The least-squares field of meshes (fit/) and the confidence stage, against closed forms: the
// solver's refinement, meshed ellipsoids, spheres and a cube as a user would bring them.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <tuple>

#include "ridges/extract/confidence.hpp"
#include "ridges/extract/extract_ridges.hpp"
#include "ridges/field/dense_grid.hpp"
#include "ridges/fit/mesh_measures.hpp"
#include "ridges/fit/point_samples.hpp"
#include "ridges/fit/spline_fit.hpp"
#include "ridges/fit/surface_samples.hpp"
#include "ridges/readers/mesh_source.hpp"
#include "ridges/run/extraction_run.hpp"
#include "ridges/run/placement.hpp"
#include "support/ellipsoid_ridges.hpp"
#include "support/meshed_surfaces.hpp"
#include "support/ridge_agreement.hpp"

namespace ridges {
namespace {

FitGrid zero_grid(Index3 size, double h, int degree) {
  FitGrid g;
  g.size = size;
  g.spacing = h;
  g.degree = degree;
  g.origin = {-0.5 * h * (size[0] - 1), -0.5 * h * (size[1] - 1), -0.5 * h * (size[2] - 1)};
  g.values.assign(static_cast<std::size_t>(size[0]) * size[1] * size[2], 0.0);
  g.free.assign(g.values.size(), 1);
  return g;
}

BSplineField field_of(const FitGrid& g) {
  return make_uniform_field(std::make_shared<DenseCoefficients>(g.size, g.values),
                            {g.spacing, g.spacing, g.spacing}, g.origin, g.degree);
}

TEST(SplineFit, RefinementReproducesTheCoarseField) {
  for (int degree : {3, 5, 7}) {
    std::mt19937_64 rng(degree);
    std::uniform_real_distribution<double> u(-1, 1), w(-0.45, 0.45);
    FitGrid fine = zero_grid({61, 57, 53}, 0.1, degree);
    FitGrid coarse = coarser_grid(fine);
    EXPECT_EQ(coarse.size[0], 31);
    EXPECT_DOUBLE_EQ(coarse.spacing, 0.2);
    for (double& v : coarse.values) v = u(rng);  // any coarse field
    refine_grid(coarse, fine);
    const BSplineField a = field_of(coarse), b = field_of(fine);
    // Away from the clamped ends (degree + 1 coarse knots in from each side).
    for (int i = 0; i < 200; ++i) {
      const double inset = 0.2 * (degree + 1);
      Vec3 p;
      for (int ax = 0; ax < 3; ++ax) {
        const double lo = a.domain().lo[ax] + inset, hi = a.domain().hi[ax] - inset;
        p[ax] = 0.5 * (lo + hi) + w(rng) * (hi - lo);
      }
      const FieldJet ja = a.evaluate(p, 2), jb = b.evaluate(p, 2);
      EXPECT_NEAR(ja.value(), jb.value(), 1e-12) << "degree " << degree;
      EXPECT_NEAR(ja(1, 1, 0), jb(1, 1, 0), 1e-9) << "degree " << degree;
    }
  }
}

// A torus (radii R, r) as the fit sees a mesh of it: samples with exact normals, the exact
// signed distance as start, free within the band mesh_field uses, three knots per feature L.
struct TorusFit {
  FitGrid grid;
  std::vector<FitSample> samples;
  SplineFitOptions options;

  TorusFit(double R, double r, double L) {
    const double h = L / 3;
    const int nu = static_cast<int>(2 * std::numbers::pi * R / (0.5 * h)) + 8;
    const int nv = static_cast<int>(2 * std::numbers::pi * r / (0.5 * h)) + 8;
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nv; ++j) {
        const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
        const Vec3 n{std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v)};
        samples.push_back({Vec3{R * std::cos(u), R * std::sin(u), 0} + r * n, n,
                           (2 * std::numbers::pi * R / nu) * (2 * std::numbers::pi * r / nv)});
      }
    grid.degree = 5;
    grid.spacing = h;
    const int pad = grid.degree + 4;
    const Index3 cells{static_cast<int>(2 * (R + r) / h) + 2 * pad,
                       static_cast<int>(2 * (R + r) / h) + 2 * pad,
                       static_cast<int>(2 * r / h) + 2 * pad};
    grid.size = cells;
    grid.origin = {-(R + r) - pad * h, -(R + r) - pad * h, -r - pad * h};
    for (int k = 0; k < cells[2]; ++k)
      for (int j = 0; j < cells[1]; ++j)
        for (int i = 0; i < cells[0]; ++i) {
          const Vec3 p = grid.origin + h * Vec3{double(i), double(j), double(k)};
          const double d = std::hypot(std::hypot(p.x, p.y) - R, p.z) - r;
          grid.values.push_back(d);
          grid.free.push_back(std::abs(d) < (grid.degree + 3) * h ? 1 : 0);
        }
    options.feature_scale = L;
  }
};

// The solver's unknowns are the free coefficients inside some sample's block
// (spline_fit.cpp): those move, coefficients farther out keep their start
// values, and whether those are free changes nothing, to the bit. The blocks are found here
// from the field's own knot vectors.
TEST(SplineFit, CoefficientsOutsideEverySamplesBlockKeepTheirStartValues) {
  TorusFit band(1.0, 0.45, 0.3);
  const FitGrid start = band.grid;
  // Per coefficient: in some sample's block, and the largest value of its basis function at a
  // sample (near 0 at a block's far corners, and there possibly just below 0 by rounding).
  std::vector<std::uint8_t> in_block(start.values.size(), 0);
  std::vector<double> weight(start.values.size(), 0.0);
  const BSplineField field = field_of(start);
  const int n = start.degree + 1;
  for (const FitSample& s : band.samples) {
    Index3 first;
    double b[3][8];
    for (int a = 0; a < 3; ++a) {
      const KnotVector& kv = field.knots(a);
      const int cell = kv.find_cell(s.position[a]);
      first[a] = kv.cell_span(cell) - start.degree;
      kv.basis_derivatives(cell, s.position[a], 0, b[a]);
    }
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const std::size_t at =
              static_cast<std::size_t>(first[0] + i) +
              static_cast<std::size_t>(start.size[0]) *
                  (first[1] + j + static_cast<std::size_t>(start.size[1]) * (first[2] + k));
          in_block[at] = 1;
          weight[at] = std::max(weight[at], b[0][i] * b[1][j] * b[2][k]);
        }
  }
  FitGrid all = band.grid;
  std::fill(all.free.begin(), all.free.end(), std::uint8_t{1});
  const SplineFitReport a = fit_spline(band.grid, band.samples, band.options);
  const SplineFitReport b = fit_spline(all, band.samples, band.options);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(band.grid.values, all.values);
  std::size_t blocks = 0;
  for (std::size_t i = 0; i < start.values.size(); ++i) {
    blocks += in_block[i];
    if (!in_block[i]) {
      ASSERT_EQ(all.values[i], start.values[i]) << i;  // in no block: kept
    } else if (weight[i] > 1e-6) {
      // Solved for (at the blocks' far corners the change can be below the value's rounding).
      ASSERT_NE(all.values[i], start.values[i]) << i;
    }
  }
  EXPECT_LT(blocks, start.values.size() / 2);  // most of the box is in no sample's block
}

// A fit that is retried finer when it strays may stop early (SplineFitOptions::give_up): the
// offsets after a check must be near the converged ones, so that a fit giving up would have
// strayed at the end too (fitted_field.hpp's margins). With two checks (after 5 and 20
// iterations here) the callback sees which one it is at; a fit it does not stop is unchanged.
TEST(SplineFit, GivesUpEarlyOnlyWhenItWouldStrayAtTheEnd) {
  const auto clearly_lost = [](const SplineFitReport& r) { return r.lost_share > 2e-3; };
  const auto lost_by_check = [](const SplineFitReport& r) {
    return r.lost_share > (r.iterations < 20 ? 4e-3 : 2e-3);
  };
  {
    TorusFit thin(1.0, 0.06, 0.9);  // a tube far thinner than the feature scale
    FitGrid whole = thin.grid, twice = thin.grid;
    const SplineFitReport end = fit_spline(whole, thin.samples, thin.options);
    thin.options.give_up = clearly_lost;
    const SplineFitReport early = fit_spline(thin.grid, thin.samples, thin.options);
    EXPECT_TRUE(early.gave_up);
    EXPECT_EQ(early.iterations, thin.options.give_up_checks.back());
    EXPECT_GT(end.iterations, early.iterations);
    EXPECT_GT(end.lost_share, 1e-3);
    // Measured: lost share 0.1 both, rms offset 0.1200 against 0.1189 at the end.
    EXPECT_NEAR(early.lost_share, end.lost_share, 0.1 * end.lost_share);
    EXPECT_NEAR(early.rms_offset, end.rms_offset, 0.1 * end.rms_offset);
    // Two checks: it gives up at the first (lost share 0.1 against 4e-3).
    thin.options.give_up = lost_by_check;
    thin.options.give_up_checks = {5, 20};
    const SplineFitReport first = fit_spline(twice, thin.samples, thin.options);
    EXPECT_TRUE(first.gave_up);
    EXPECT_EQ(first.iterations, 5);
  }
  {
    TorusFit thick(1.0, 0.45, 0.3);  // the tube is three features thick: nothing is lost
    FitGrid plain = thick.grid, twice = thick.grid;
    const SplineFitReport a = fit_spline(plain, thick.samples, thick.options);
    thick.options.give_up = clearly_lost;
    const SplineFitReport b = fit_spline(thick.grid, thick.samples, thick.options);
    EXPECT_FALSE(b.gave_up);
    EXPECT_LT(a.lost_share, 1e-3);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(plain.values, thick.grid.values);  // the check changes nothing it does not stop
    thick.options.give_up = lost_by_check;
    thick.options.give_up_checks = {5, 20};
    const SplineFitReport c = fit_spline(twice, thick.samples, thick.options);
    EXPECT_FALSE(c.gave_up);
    EXPECT_EQ(a.iterations, c.iterations);
    EXPECT_EQ(plain.values, twice.values);
  }
}

TEST(MeshMeasures, NoiseSeesJitterNotCurvatureOrSampling) {
  // A finely meshed sphere of radius 1: smooth, whatever its triangles; jitter of 1e-3 along the
  // normals is measured as such.
  const TriangleMesh clean = test::meshed_ellipsoid(1, 1, 1, 60);
  const std::vector<Vec3> v = vertices_of(clean);
  const std::vector<std::array<std::int32_t, 3>> t = test::triangles_of(clean);
  std::vector<Vec3> projected = v, jittered = v;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 1e-3);
  for (std::size_t i = 0; i < v.size(); ++i) {
    projected[i] = normalized(v[i]);
    jittered[i] = (1 + n(rng)) * projected[i];
  }
  const MeshMeasures exact = measure_mesh(projected, t), noisy = measure_mesh(jittered, t);
  EXPECT_NEAR(exact.typical_curvature(), 1.0, 0.02);
  // The umbrella's mean curvature (an open sheet's typical curvature) is the sphere's too, and
  // the jitter hardly moves it (each height is averaged over its ring).
  EXPECT_NEAR(exact.mean_curvature, 1.0, 0.05);
  EXPECT_NEAR(noisy.mean_curvature, 1.0, 0.1);
  MeshMeasures sheet = exact;
  sheet.encloses = false;
  EXPECT_EQ(sheet.typical_curvature(), exact.mean_curvature);
  // A flat sheet of unit edges, jittered by 0.01: its ring-averaged umbrella curvature is
  // 0.0033 rms of noise alone, which is taken off (the jitter is measured).
  TriangleMesh flat;
  const int side = 100;
  std::normal_distribution<double> dz(0, 0.01);
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i)
      flat.xyz.insert(flat.xyz.end(), {float(i), float(j), float(dz(rng))});
  for (int j = 0; j + 1 < side; ++j)
    for (int i = 0; i + 1 < side; ++i) {
      const int a = j * side + i, b = a + 1, c = a + side, d = c + 1;
      flat.faces.insert(flat.faces.end(), {a, b, d, a, d, c});
    }
  const MeshMeasures plane = measure_mesh(vertices_of(flat), test::triangles_of(flat));
  EXPECT_NEAR(plane.noise, 0.01, 0.002);
  EXPECT_LT(plane.mean_curvature, 0.0015) << "the jitter's own curvature is taken off";
  EXPECT_LT(exact.noise, 2e-4) << "vertices on the sphere";
  EXPECT_NEAR(noisy.noise, 1e-3, 4e-4) << "white jitter of 1e-3";
}

TEST(Confidence, ExactSurfacesAreCertainAndNoiseLowersIt) {
  Ridge r;
  r.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  r.k1 = {2, 2, 2};
  r.k2 = {0, 0, 0};
  r.phi_slope = {1, 1, 1};
  std::vector<Ridge> ridges = {r};
  assess_ridges(ridges, {});
  EXPECT_EQ(ridges[0].confidence, 1.0);
  double last = 1;
  for (double noise : {1e-5, 1e-4, 1e-3, 1e-2}) {
    ridges = {r};
    const ConfidenceModel model{noise, 0.5};
    assess_ridges(ridges, model);
    // z = slope * L / 2 / (noise (2 pi / L)^3 / 2) / sqrt(1 + (0.6 k1 L)^2); the separation is
    // far above its noise.
    const double bend = kSlopeNoiseCurvature * 2 * 0.5;
    const double z = 0.25 / model.third_derivative_noise() / std::sqrt(1 + bend * bend);
    EXPECT_NEAR(ridges[0].confidence, confidence_of(z), 1e-3) << noise;
    EXPECT_LT(ridges[0].confidence, last + 1e-12);
    last = ridges[0].confidence;
  }
  EXPECT_LT(last, 0.1);
  EXPECT_NEAR(confidence_of(1), 0.3935, 1e-4);
}

ExtractionResult extract_mesh(const TriangleMesh& mesh, LoadedSource* out = nullptr,
                              double min_confidence = 0.5 /* the CLI's default */) {
  const LoadedSource src = mesh_to_surface(mesh, SourceSpec{});
  ExtractionOptions o;
  o.min_confidence = min_confidence;
  ExtractionResult r = extract_ridges(src.surface, options_for_source(o, src));
  to_world(r, nullptr, src.world_from_field, std::nullopt);  // the mesh's frame (mesh_frame.hpp)
  if (out) *out = src;
  return r;
}

// Issue 11's acceptance for the meshed ellipsoid at the defaults, at 100 and 50 samples. At 50
// the noise asks for a feature scale of 1.91, 0.32 of the size, past the quarter-size clamp
// (MeshScales::wider): at the clamp the weak min ridge x = 0 was hidden (confidence 0.17) and
// looped at a pole. At 100 samples (20 edges per feature) the fit has five knots per feature
// (knot_spacing): at three, the min ridges' share on the closed form held only where the fit
// stopped (100 % at 80 iterations, 89 % converged, anything between with any change to the
// iterate); at five it is 96-100 % at 60, 80, 100, 150 and 400 iterations.
void expect_issue_11_acceptance(const test::EllipsoidMatch& m) {
  EXPECT_LE(m.ridges, 10u);
  EXPECT_GE(m.length_on[0], 0.95) << "max ridges";
  EXPECT_GE(m.covered[0], 0.95) << "max ridges";
  EXPECT_GE(m.length_on[1], 0.95) << "min ridges";
  EXPECT_GE(m.covered[1], 0.95) << "min ridges";
  EXPECT_EQ(m.umbilics_near, 4u);
  EXPECT_EQ(m.umbilics_spurious, 0u);
}

// Issue 11's meshed ellipsoid: x^2/9 + y^2/4 + z^2 = 1 meshed from 100 samples along its longest
// side, vertices where the sampled function crosses (not on the surface).
TEST(MeshFit, MeshedEllipsoidGivesItsRidgesAndUmbilics) {
  const test::EllipsoidRidges truth(3, 2, 1);
  const double d = truth.diagonal();
  for (int samples : {100, 50}) {
    LoadedSource src;
    const ExtractionResult all = extract_mesh(test::meshed_ellipsoid(3, 2, 1, samples), &src, 0.0);
    ExtractionResult shown = all;  // what the default min_confidence keeps
    std::erase_if(shown.ridges, [](const Ridge& x) { return x.confidence < 0.5; });
    std::erase_if(shown.umbilics, [](const Umbilic& x) { return x.confidence < 0.5; });
    const test::EllipsoidMatch m = truth.match(shown, 0.005 * d, 0.01 * d);
    SCOPED_TRACE(std::to_string(samples) + " samples, feature scale " +
                 std::to_string(src.feature_scale));
    expect_issue_11_acceptance(m);
    // The min ridge x = 0 is weak (k2 barely changes across it). At 100 samples (20 edges per
    // feature) the fit averages the vertices' noise and it stands out (confidence 0.73 at five
    // knots per feature, 0.81 at three; 0.42 before the model took the averaging into account,
    // confidence.hpp); at 50 the scale of its noise smooths enough of it (0.89). Everything
    // kept, nothing else is there.
    const test::EllipsoidMatch a = truth.match(all, 0.005 * d, 0.01 * d);
    EXPECT_GE(a.covered[1], 0.95) << "min ridges, all kept";
    EXPECT_GE(a.length_on[1], 0.9) << "min ridges, all kept";
  }
}

// Tracing skips seeds below half the confidence filter (tracing.hpp): what is shown must be what
// filtering everything traced shows. A jittered mesh, so that much of what is traced is weak.
TEST(MeshFit, SeedsBelowHalfTheFilterHideNothingItShows) {
  TriangleMesh mesh = test::meshed_ellipsoid(3, 2, 1, 50);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1);
  const double h = 6.0 / 50;
  for (float& x : mesh.xyz) x += static_cast<float>(0.2 * h * g(rng));
  LoadedSource src;
  const ExtractionResult all = extract_mesh(mesh, &src, 0.0);
  ExtractionResult filtered = all;
  std::erase_if(filtered.ridges, [](const Ridge& x) { return x.confidence < 0.5; });
  const ExtractionResult shown = extract_mesh(mesh, nullptr, 0.5);
  const std::size_t weak = all.ridges.size() - filtered.ridges.size();
  EXPECT_GE(weak, 10u) << "half the traced ridges are weak here (17 of 34)";
  EXPECT_GT(shown.stats.seeds_below_confidence, 0);
  EXPECT_EQ(all.stats.seeds_below_confidence, 0) << "nothing skipped with everything kept";
  const test::RidgeAgreement a =
      test::agreement(filtered, shown, 0.005 * test::EllipsoidRidges(3, 2, 1).diagonal());
  for (int k = 0; k < 2; ++k)
    for (int d = 0; d < 2; ++d) EXPECT_GE(a.share[k][d], 0.98) << (k ? "min" : "max") << ", " << d;
}

// The same turned and moved: the field is fitted in the mesh's own frame (fit/mesh_frame.hpp),
// so the ridges turn with it. (On a grid fixed in the world the rotated mesh gave 8-29 ridges,
// and 20-43 % of its min ridges on the true ones.)
TEST(MeshFit, RotatedMeshedEllipsoidGivesTheRidgesOfTheUnrotatedOne) {
  const test::EllipsoidRidges truth(3, 2, 1);
  const double d = truth.diagonal();
  std::mt19937_64 rng(7);
  for (int samples : {100, 50}) {
    const ExtractionResult plain = extract_mesh(test::meshed_ellipsoid(3, 2, 1, samples));
    for (int trial = 0; trial < 2; ++trial) {
      const test::Rotation R = test::random_rotation(rng);
      const Vec3 t{0.3 + trial, -0.2, 0.7 - 2 * trial};
      ExtractionResult r = extract_mesh(test::meshed_ellipsoid(3, 2, 1, samples, R, t));
      truth.move_back(r, R, t);
      SCOPED_TRACE(std::to_string(samples) + " samples, rotation " + std::to_string(trial));
      const test::EllipsoidMatch m = truth.match(r, 0.005 * d, 0.01 * d);
      expect_issue_11_acceptance(m);
      // Measured 100 %: the same ridges as the unrotated mesh's, to the vertices' rounding.
      EXPECT_GE(test::agreement(plain, r, 0.005 * d).worst(), 0.99);
    }
  }
}

// The fit adds every sample's share in a fixed order: the same field on one thread or many.
TEST(MeshFit, FieldDoesNotDependOnTheThreads) {
  const TriangleMesh mesh = test::meshed_ellipsoid(3, 2, 1, 50);
  const LoadedSource many = mesh_to_surface(mesh, SourceSpec{});
  LoadedSource one;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = mesh_to_surface(mesh, SourceSpec{});
  }
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 100; ++i) {
    const Vec3 p{3 * u(rng), 2 * u(rng), u(rng)};
    EXPECT_EQ(many.surface.field->value(p), one.surface.field->value(p)) << i;
  }
}

TEST(MeshFit, MeshedSphereHasNoRidgesAndSaysSo) {
  const ExtractionResult r = extract_mesh(test::meshed_ellipsoid(1, 1, 1, 40));
  EXPECT_TRUE(r.ridges.empty()) << r.ridges.size();
  EXPECT_TRUE(r.umbilics.empty()) << r.umbilics.size();
  ASSERT_FALSE(r.stats.notes.empty());
  EXPECT_NE(r.stats.notes.front().find("sphere"), std::string::npos) << r.stats.notes.front();
}

// Clouds at the defaults (no --scale): the fitted field at the scale the cloud's spacing and
// noise give, as for a mesh. The ellipsoid cloud of the test above gets its ridges (measured:
// L 1.50, 7 ridges, 0.99 of the max ridges on the truth, 0.99 covered, the 4 umbilics); the
// points of a sphere give no ridges and say so (16,373 ridges before points had a noise floor);
// half a sphere encloses nothing and gets the distance field of spheres, with a notice.
TEST(PointFit, DefaultsFollowTheCloud) {
  const LoadedSource src = points_to_surface(vertices_of(test::meshed_ellipsoid(3, 2, 1, 50)), {});
  EXPECT_EQ(src.kind, "points");
  EXPECT_GT(src.feature_scale, 0);
  ExtractionOptions o;
  o.min_confidence = 0.5;
  ExtractionResult r = extract_ridges(src.surface, options_for_source(o, src));
  to_world(r, nullptr, src.world_from_field, std::nullopt);
  const test::EllipsoidMatch m = test::EllipsoidRidges(3, 2, 1).match(r);
  EXPECT_LE(m.ridges, 12u);
  EXPECT_GE(m.length_on[0], 0.9);
  EXPECT_GE(m.covered[0], 0.95);
  EXPECT_EQ(m.umbilics_near, 4u);
  EXPECT_EQ(m.umbilics_spurious, 0u);

  const LoadedSource sphere = points_to_surface(test::fibonacci_sphere(3000), {});
  const ExtractionResult none = extract_ridges(sphere.surface, options_for_source(o, sphere));
  EXPECT_EQ(none.ridges.size(), 0u);
  ASSERT_FALSE(none.stats.notes.empty());
  EXPECT_NE(none.stats.notes[0].find("(a sphere)"), std::string::npos) << none.stats.notes[0];

  const LoadedSource half = points_to_surface(test::fibonacci_sphere(3000, true), {});
  bool said = false;
  for (const std::string& n : half.notices) said |= n.find("encloses nothing") != std::string::npos;
  EXPECT_TRUE(said);
}

// The samples a point cloud's quadric patches add between its points lie on the surface the
// points sample, with its normals: a sphere of radius 2 from 4,000 evenly spread points.
TEST(PointFit, PatchSamplesLieOnTheSurfaceWithItsNormals) {
  const int n = 4000;
  const double radius = 2;
  std::vector<Vec3> points = test::fibonacci_sphere(n);
  for (Vec3& p : points) p = radius * p;
  const double spacing = radius * std::sqrt(4 * std::numbers::pi / n);  // about
  const PointSamples plain = sample_points(points, 2.5 * spacing);
  const PointSamples patched = sample_points(points, 2.5 * spacing, {}, 0.5 * spacing);
  ASSERT_EQ(plain.samples.size(), static_cast<std::size_t>(n));
  ASSERT_EQ(patched.samples.size(), 7 * plain.samples.size());
  double weight[2] = {0, 0}, off = 0, turn = 0, ring = 0;
  for (const FitSample& s : plain.samples) weight[0] += s.weight;
  for (std::size_t i = 0; i < patched.samples.size(); ++i) {
    const FitSample& s = patched.samples[i];
    weight[1] += s.weight;
    off = std::max(off, std::abs(norm(s.position) - radius));
    turn =
        std::max(turn, std::acos(std::min(1.0, std::abs(dot(s.normal, normalized(s.position))))));
    if (i % 7)
      ring = std::max(
          ring, std::abs(norm(s.position - patched.samples[i - i % 7].position) - 0.5 * spacing));
  }
  EXPECT_NEAR(weight[1], weight[0], 1e-9 * weight[0]) << "the points' weight is shared, not added";
  // A quadric through a sphere's points, half a spacing (0.03) from the point. Measured: 1.5e-5
  // off the sphere, normals within 1.7e-4 rad, the ring within 2e-5 of its radius.
  EXPECT_LT(off, 1e-4 * radius);
  EXPECT_LT(turn, 1e-3) << "the plane's normals alone tilted by up to 0.013";
  EXPECT_LT(ring, 0.01 * spacing) << "the ring lies half a spacing around its point";
}

// The meshed ellipsoid's vertices alone, as a scanner's point cloud (no normals, no faces), in
// a random frame: with --scale, the fitted field of the points (quadric normals, a solid from
// the union of spheres as start) gives the closed-form max ridges and umbilics; it measures the
// same noise as the mesh path does from the triangles. (The distance field of old had no surface at
// all at its isovalue for this cloud.) Not yet as good as the mesh's fit: see README.
TEST(PointFit, PointCloudOfTheEllipsoidGivesItsRidges) {
  std::mt19937_64 rng(5);
  const test::Rotation R = test::random_rotation(rng);
  const Vec3 t{0.4, 0.1, -0.3};
  const TriangleMesh mesh = test::meshed_ellipsoid(3, 2, 1, 50, R, t);
  const std::vector<Vec3> points = vertices_of(mesh);
  SourceSpec spec;
  spec.scale = 1.5;  // as the mesh's default (PointFit.DefaultsFollowTheCloud: the cloud's own)
  const LoadedSource src = points_to_surface(points, spec);
  LoadedSource from_mesh;
  extract_mesh(mesh, &from_mesh);
  EXPECT_NEAR(src.noise, from_mesh.noise, 0.25 * from_mesh.noise);
  ExtractionOptions o;
  o.min_confidence = 0.5;
  ExtractionResult r = extract_ridges(src.surface, options_for_source(o, src));
  to_world(r, nullptr, src.world_from_field, std::nullopt);  // the cloud's own frame
  const test::EllipsoidRidges truth(3, 2, 1);
  truth.move_back(r, R, t);
  const test::EllipsoidMatch m = truth.match(r);
  // The same cloud unrotated: the fit turns with the cloud (its own frame, fit/mesh_frame.hpp).
  const LoadedSource plain_src =
      points_to_surface(vertices_of(test::meshed_ellipsoid(3, 2, 1, 50)), spec);
  ExtractionResult plain = extract_ridges(plain_src.surface, options_for_source(o, plain_src));
  to_world(plain, nullptr, plain_src.world_from_field, std::nullopt);
  const test::RidgeAgreement ag = test::agreement(plain, r, 0.005 * truth.diagonal());
  std::printf(
      "rotated cloud: %zu ridges, max %.3f on the truth, %.3f covered, min %.3f on; "
      "against the unrotated cloud max %.3f %.3f, min %.3f %.3f\n",
      m.ridges, m.length_on[0], m.covered[0], m.length_on[1], ag.share[0][0], ag.share[0][1],
      ag.share[1][0], ag.share[1][1]);
  // Measured 9 ridges, 0.87 on, 0.98 covered; max ridges 0.98 / 0.87 of the unrotated cloud's
  // (on a grid fixed in the world: 17 ridges, 0.78 on, 0.87 / 0.77). The sparse cloud's weak
  // min ridges still move (0.76 / 0.76; 0.73 on the truth; without the quadric patch samples
  // 0.71 / 0.70 and 0.69).
  EXPECT_LE(m.ridges, 12u);
  EXPECT_GE(m.length_on[0], 0.8);
  EXPECT_GE(m.covered[0], 0.95);
  EXPECT_GE(ag.share[0][0], 0.8);
  EXPECT_GE(ag.share[0][1], 0.8);
  EXPECT_EQ(m.umbilics_near, 4u);
  EXPECT_EQ(m.umbilics_spurious, 0u);
}

TriangleMesh cube_mesh() {
  TriangleMesh cube;
  for (int i = 0; i < 8; ++i)
    cube.xyz.insert(cube.xyz.end(), {i & 1 ? 1.f : -1.f, i & 2 ? 1.f : -1.f, i & 4 ? 1.f : -1.f});
  cube.faces = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  return cube;
}

// A mesh's samples stand for its area once: a point on an edge that both its triangles' lattices
// have is one sample with both shares on a smooth mesh (the ellipsoid: no two samples at one
// place with one normal; its marching-cubes mesh has a few distinct vertices at one place,
// which keep their own normals); across a crease (the cube's edges, where each face keeps its
// own normal) each side keeps its own.
TEST(SurfaceSamples, SharedEdgePointsAreOneSampleExceptAcrossACrease) {
  for (const TriangleMesh& mesh : {test::meshed_ellipsoid(3, 2, 1, 30), cube_mesh()}) {
    const std::vector<Vec3> v = vertices_of(mesh);
    const std::vector<std::array<std::int32_t, 3>> t = test::triangles_of(mesh);
    const bool cube = v.size() == 8;
    MeshSamplingOptions options;
    options.spacing = cube ? 0.5 : 0.12;  // lattices of 2..6 per triangle on the ellipsoid
    const std::vector<FitSample> samples = sample_mesh(v, t, options);
    double area = 0, weight = 0;
    for (const auto& f : t) area += 0.5 * norm(cross(v[f[1]] - v[f[0]], v[f[2]] - v[f[0]]));
    for (const FitSample& s : samples) weight += s.weight;
    EXPECT_NEAR(weight, area, 1e-9 * area);
    std::vector<std::size_t> order(samples.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      const Vec3 &p = samples[a].position, &q = samples[b].position;
      return std::tie(p.x, p.y, p.z) < std::tie(q.x, q.y, q.z);
    });
    int twins = 0, crease_twins = 0;
    for (std::size_t i = 0; i + 1 < order.size(); ++i)
      for (std::size_t j = i + 1; j < order.size(); ++j) {
        const FitSample &a = samples[order[i]], &b = samples[order[j]];
        if (b.position.x - a.position.x > 1e-6) break;
        if (norm(a.position - b.position) > 1e-6) continue;
        const double turn = dot(a.normal, b.normal);
        twins += turn > 1 - 1e-9;
        crease_twins += turn < 0.5;
      }
    if (cube) {
      // Spacing 0.5: every triangle's lattice is 6 (its diagonal is 2.8 long), so each of the 12
      // edges has 5 points inside, one per face on either side; the diagonals' are merged.
      EXPECT_EQ(crease_twins, 12 * 5);
      EXPECT_EQ(twins, 0);
    } else {
      EXPECT_EQ(twins, 0);
    }
  }
}

// Phong points with shape factor 1/2 lie on a sphere through the vertices to second order: the
// flat triangle sags by sum b_i b_j |p_i - p_j|^2 / 2R, and the projections onto the corners'
// tangent planes add twice that (3/4, Boubekeur and Alexa's choice for display, overshoots by
// half the sag: a coarse mesh's fit then curves every facet 1.5 times and creases at its
// vertices, which gave a subdivided cube two crests beside each edge).
TEST(SurfaceSamples, PhongPointsLieOnACoarselyMeshedSphere) {
  TriangleMesh mesh = test::meshed_ellipsoid(1, 1, 1, 12);
  std::vector<Vec3> v = vertices_of(mesh);
  for (Vec3& p : v) p = normalized(p);
  const std::vector<std::array<std::int32_t, 3>> t = test::triangles_of(mesh);
  MeshSamplingOptions options;
  options.spacing = 0.05;  // about four lattice steps per edge
  double flat2 = 0, phong2 = 0;
  std::size_t count = 0;
  for (const FitSample& s : sample_mesh(v, t, options)) {
    double sag = 0;
    // The flat point's sag: where the sample's ray from the centre meets the plane of the
    // triangle it lies over, its distance below the sphere (the samples do not say which
    // triangle they came from; the Phong offset is nearly radial on a sphere).
    const double r = norm(s.position);
    if (std::abs(r - 1) < 1e-12) continue;  // a vertex
    for (const auto& f : t) {
      const Vec3 n = normalized(cross(v[f[1]] - v[f[0]], v[f[2]] - v[f[0]]));
      const double d = dot(v[f[0]], n);  // the plane's distance from the centre
      const Vec3 q = (d / dot(normalized(s.position), n)) * normalized(s.position);
      const Vec3 b0 = cross(v[f[1]] - q, v[f[2]] - q), b1 = cross(v[f[2]] - q, v[f[0]] - q),
                 b2 = cross(v[f[0]] - q, v[f[1]] - q);
      if (dot(b0, n) >= -1e-12 && dot(b1, n) >= -1e-12 && dot(b2, n) >= -1e-12) {
        sag = 1 - norm(q);
        break;
      }
    }
    flat2 += sag * sag;
    phong2 += (r - 1) * (r - 1);
    ++count;
  }
  ASSERT_GT(count, 1000u);
  const double flat = std::sqrt(flat2 / count), phong = std::sqrt(phong2 / count);
  // Measured: flat 3.8e-3, Phong 3.2e-4 (from the corner normals' error); 1.7e-3 at 3/4.
  EXPECT_LT(phong, 0.1 * flat);
}

// The add-on test's ellipsoid: a 192 x 96 UV sphere scaled to 3, 2, 1. Its fit at the mesh's
// own scale converges to offsets half the limit, from three times it after 5 iterations: a
// give-up check that early halved the scale (fitted_field.hpp) and left one ridge shown.
TEST(MeshFit, UvEllipsoidKeepsItsScaleAndItsRidges) {
  LoadedSource src;
  const ExtractionResult r = extract_mesh(test::uv_ellipsoid(3, 2, 1, 192, 96), &src);
  EXPECT_NEAR(src.feature_scale, 0.710, 0.005) << "measured 0.7103; halved 0.355";
  const test::EllipsoidRidges truth(3, 2, 1);
  const test::EllipsoidMatch m = truth.match(r);
  EXPECT_LE(m.ridges, 10u);
  EXPECT_GE(m.length_on[0], 0.95);
  EXPECT_GE(m.covered[0], 0.95) << "max ridges (z = 0 crest, y = 0 hyperbolic)";
  EXPECT_GE(m.length_on[1], 0.95);
  EXPECT_EQ(m.umbilics_near, 4u);
  EXPECT_EQ(m.umbilics_spurious, 0u);
}

// Every size the field takes from the mesh (its scale, knots, noise cap) is rotation invariant:
// a cube's bounding box is 1.7x longer along a diagonal, and with it the scale was.
TEST(MeshFit, FeatureScaleAndNoiseDoNotTurnWithTheMesh) {
  std::mt19937_64 rng(3);
  const test::Rotation R = test::random_rotation(rng);
  for (const TriangleMesh& mesh : {cube_mesh(), test::meshed_ellipsoid(3, 2, 1, 40)}) {
    TriangleMesh turned = mesh;
    for (std::size_t i = 0; i < turned.xyz.size(); i += 3) {
      const Vec3 p = R.apply({mesh.xyz[i], mesh.xyz[i + 1], mesh.xyz[i + 2]});
      for (int a = 0; a < 3; ++a) turned.xyz[i + a] = static_cast<float>(p[a]);
    }
    const LoadedSource plain = mesh_to_surface(mesh, SourceSpec{});
    const LoadedSource rotated = mesh_to_surface(turned, SourceSpec{});
    EXPECT_NEAR(rotated.feature_scale, plain.feature_scale, 1e-5 * plain.feature_scale);
    EXPECT_NEAR(rotated.noise, plain.noise, 1e-3 * plain.noise);
  }
}

// Each triangle repeated (once as it is, once reversed) counts once: the same closed fit, scale
// and noise as the plain mesh, and a notice (repeats made the surface non-manifold, and a
// million of them made the memory estimate "2.25e+04 GB").
TEST(MeshFit, RepeatedTrianglesCountOnce) {
  const TriangleMesh mesh = test::meshed_ellipsoid(3, 2, 1, 40);
  TriangleMesh repeated = mesh;
  for (std::size_t f = 0; f < mesh.faces.size(); f += 3) {
    repeated.faces.insert(repeated.faces.end(), mesh.faces.begin() + f, mesh.faces.begin() + f + 3);
    for (int k = 2; k >= 0; --k) repeated.faces.push_back(mesh.faces[f + k]);
  }
  const LoadedSource plain = mesh_to_surface(mesh, SourceSpec{});
  const LoadedSource thrice = mesh_to_surface(repeated, SourceSpec{});
  EXPECT_EQ(thrice.feature_scale, plain.feature_scale);
  EXPECT_EQ(thrice.noise, plain.noise);
  const std::string count = std::to_string(2 * mesh.faces.size() / 3);
  bool noticed = false;
  for (const std::string& n : thrice.notices) {
    EXPECT_EQ(n.find("not manifold"), std::string::npos) << n;
    noticed |= n == count + " repeated triangles were ignored";
  }
  EXPECT_TRUE(noticed);
}

// Blender's default cube: 8 vertices, 12 triangles. Its field rounds the edges at the feature
// scale: each edge becomes a crest.
TEST(MeshFit, CubeGivesTwelveEdgeCrests) {
  const ExtractionResult r = extract_mesh(cube_mesh());
  int edges_found = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int s = 0; s < 4; ++s) {
      // The edge along `axis` at the other two coordinates (+-1, +-1).
      bool found = false;
      for (const Ridge& ridge : r.ridges) {
        if (ridge.curvature != Curvature::Max || ridge.length < 1.2) continue;
        int near = 0;
        for (const Vec3& p : ridge.points) {
          const int a = (axis + 1) % 3, b = (axis + 2) % 3;
          const double da = std::abs(p[a] - (s & 1 ? 1 : -1)),
                       db = std::abs(p[b] - (s & 2 ? 1 : -1));
          near += da < 0.3 && db < 0.3;
        }
        found |= near > 0.8 * ridge.points.size();
      }
      edges_found += found;
    }
  EXPECT_EQ(edges_found, 12);
  // And nothing else: its rounded corners are the fit's, not the mesh's. The confidence takes
  // the noise uncapped (mesh_noise caps it for the scale only); with the cap, 44 weaker ridges
  // around the corners and along the edges showed at confidence 0.6-1.
  EXPECT_EQ(r.ridges.size(), 12u);
}

}  // namespace
}  // namespace ridges
