// The noise model of voxel volumes (volume_noise.hpp) against independent measures: a known
// white noise added to smooth volumes, Monte Carlo derivatives of a B-spline over pure noise,
// and Gaussian smoothing that must keep polynomials and honour the voxel spacing.
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <cstdio>
#include <cstdlib>

#include "ridges/error.hpp"
#include "ridges/extract/extract_ridges.hpp"
#include "ridges/field/dense_grid.hpp"
#include "ridges/readers/load_source.hpp"
#include "ridges/readers/volume_files.hpp"
#include "ridges/readers/volume_noise.hpp"
#include "ridges/run/extraction_run.hpp"
#include "ridges/run/placement.hpp"
#include "support/ellipsoid_ridges.hpp"
#include "support/raw_volume.hpp"
#include "support/temp_dir.hpp"

namespace ridges {
namespace {

// The ellipsoid x^2/9 + y^2/4 + z^2 = 1 as a density (inside above the isovalue 0), sampled
// h apart, plus white noise of standard deviation `sigma`.
DenseGrid ellipsoid_volume(double h, double sigma, unsigned seed, Vec3 spacing_scale = {1, 1, 1}) {
  DenseGrid g;
  const Vec3 spacing{h * spacing_scale.x, h * spacing_scale.y, h * spacing_scale.z};
  for (int a = 0; a < 3; ++a) g.size[a] = static_cast<int>(std::ceil(8.0 / spacing[a])) + 1;
  g.spacing = spacing;
  g.origin = {-0.5 * spacing.x * (g.size[0] - 1), -0.5 * spacing.y * (g.size[1] - 1),
              -0.5 * spacing.z * (g.size[2] - 1)};
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, sigma > 0 ? sigma : 1);
  g.values.resize(static_cast<std::size_t>(g.size[0]) * g.size[1] * g.size[2]);
  std::size_t n = 0;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const double x = g.origin.x + i * spacing.x, y = g.origin.y + j * spacing.y,
                     z = g.origin.z + k * spacing.z;
        g.values[n++] = 1 - (x * x / 9 + y * y / 4 + z * z) + (sigma > 0 ? noise(rng) : 0.0);
      }
  return g;
}

TEST(VolumeNoise, MeasuresTheWhiteNoiseAddedToASmoothVolume) {
  EXPECT_LT(voxel_noise(ellipsoid_volume(0.1, 0, 1), 0), 1e-6);  // a quadric: no residual
  for (double sigma : {0.003, 0.03}) {
    const double measured = voxel_noise(ellipsoid_volume(0.1, sigma, 2), 0);
    EXPECT_NEAR(measured, sigma, 0.05 * sigma) << sigma;
  }
}

// The rms of the field's second, third and fourth x-derivatives at `count` random points of the
// cube [lo, hi]^3: the Monte Carlo spread the noise model is checked against.
struct DerivativeSpread {
  double second, third, fourth;
};
DerivativeSpread derivative_spread(const BSplineField& field, double lo, double hi,
                                   std::mt19937_64& rng, int count = 20000) {
  std::uniform_real_distribution<double> u(lo, hi);
  double sum2 = 0, sum3 = 0, sum4 = 0;
  for (int i = 0; i < count; ++i) {
    const FieldJet jet = field.evaluate({u(rng), u(rng), u(rng)}, 4);
    sum2 += jet(2, 0, 0) * jet(2, 0, 0);
    sum3 += jet(3, 0, 0) * jet(3, 0, 0);
    sum4 += jet(4, 0, 0) * jet(4, 0, 0);
  }
  return {std::sqrt(sum2 / count), std::sqrt(sum3 / count), std::sqrt(sum4 / count)};
}

// The field's third derivative over a volume of pure white noise, at random points: its
// spread is what volume_noise predicts from the kernel (with and without a blur).
TEST(VolumeNoise, ThirdDerivativeNoiseMatchesMonteCarlo) {
  for (double blur : {0.0, 1.5}) {
    DenseGrid g;
    g.size = {40, 40, 40};
    g.spacing = {0.5, 0.5, 0.5};
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0, 1);
    g.values.resize(40 * 40 * 40);
    for (double& v : g.values) v = noise(rng);
    blur_grid(g, {blur, blur, blur});
    // volume_noise divides by |grad f| and averages the axes: on a cube of voxels and a ramp of
    // unit slope (its isosurface a plane) it predicts each axis's own spread per unit noise.
    const DerivativeSpread spread = derivative_spread(make_grid_field(g, 5), 3, 16.5, rng);
    const double predicted2 = spread.second, predicted3 = spread.third, predicted4 = spread.fourth;
    EXPECT_GT(predicted3, 0);
    // The model's ratio of third to second derivative noise is independent of the gradient.
    VolumeNoise model;
    {
      DenseGrid raw;
      raw.size = {40, 40, 40};
      raw.spacing = g.spacing;
      raw.values.resize(40 * 40 * 40);
      std::mt19937_64 rng3(6);
      for (int k = 0; k < 40; ++k)
        for (int j = 0; j < 40; ++j)
          for (int i = 0; i < 40; ++i)
            raw.values[i + 40 * (j + 40 * k)] = 0.5 * i + 0.01 * noise(rng3);  // slope 1
      DenseGrid smooth = raw;
      blur_grid(smooth, {blur, blur, blur});
      model = volume_noise(raw, make_grid_field(smooth, 5), 10, 5, {blur, blur, blur});
    }
    ASSERT_GT(model.voxel_sigma, 0);
    EXPECT_NEAR(model.voxel_sigma, 0.01, 0.001);
    EXPECT_NEAR(model.gradient, 1, 0.01);
    // Per unit voxel noise and unit gradient, against the Monte Carlo spread.
    EXPECT_NEAR(model.curvature_sigma / model.voxel_sigma, predicted2, 0.06 * predicted2) << blur;
    EXPECT_NEAR(model.third_sigma / model.voxel_sigma, predicted3, 0.06 * predicted3) << blur;
    EXPECT_NEAR(model.slope_sigma / model.voxel_sigma, predicted4, 0.06 * predicted4) << blur;
  }
}

// Noise that a scanner has correlated (white noise blurred over `correlation` voxels) does not
// average away as white noise would, so what it leaves in a field smoothed over several voxels
// (--scale) is underestimated from single voxels. Measured over block means of the smoothing's
// width it is not: the model's derivative noise against the Monte Carlo spread over pure noise
// of the same kind, with and without the blocks.
struct NoiseRatios {
  double curvature, third, slope;
};
NoiseRatios model_over_monte_carlo(double correlation, double blur, bool blocks) {
  const int n = 48;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0, 1);
  DenseGrid noise;
  noise.size = {n, n, n};
  noise.spacing = {0.5, 0.5, 0.5};
  noise.values.resize(n * n * n);
  for (double& v : noise.values) v = normal(rng);
  if (correlation > 0) blur_grid(noise, {correlation, correlation, correlation});
  // The noise over a ramp of unit slope (its isosurface a plane), as the model sees a scan.
  DenseGrid raw = noise;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        raw.values[i + n * (j + n * k)] = 0.5 * i + 0.01 * raw.values[i + n * (j + n * k)];
  const Vec3 b{blur, blur, blur};
  DenseGrid smooth = raw;
  blur_grid(smooth, b);
  const VoxelNoiseSample sample =
      sample_voxel_noise(raw, 12, blocks ? noise_block_width(5, b) : Vec3{1, 1, 1});
  const VolumeNoise model = volume_noise(sample, make_grid_field(smooth, 5), 12, 5, b);
  blur_grid(noise, b);
  const DerivativeSpread spread =
      derivative_spread(make_grid_field(noise, 5), 5, 0.5 * n - 5.5, rng);
  const double scale = 0.01;  // the noise's amplitude in `raw`
  return {model.curvature_sigma / (scale * spread.second),
          model.third_sigma / (scale * spread.third), model.slope_sigma / (scale * spread.fourth)};
}

TEST(VolumeNoise, CorrelatedNoiseIsMeasuredAtTheSmoothingsWidth) {
  for (double blur : {1.5, 3.0}) {
    for (double correlation : {0.0, 1.0, 2.0}) {
      const NoiseRatios with = model_over_monte_carlo(correlation, blur, true);
      const NoiseRatios without = model_over_monte_carlo(correlation, blur, false);
      for (double r : {with.curvature, with.third, with.slope}) {
        if (correlation == 0) {
          EXPECT_NEAR(r, 1, 0.12) << blur;  // white noise: the blocks change nothing
        } else {
          EXPECT_GT(r, 0.45) << blur << " " << correlation;
          EXPECT_LT(r, 2) << blur << " " << correlation;
        }
      }
      // From single voxels alone the correlated noise is underestimated 10-200 times.
      if (correlation > 0) {
        for (double r : {without.curvature, without.third, without.slope})
          EXPECT_LT(r, 0.1) << blur << " " << correlation;
      }
    }
  }
}

TEST(VolumeNoise, BlurKeepsLinesAndHonoursTheSpacing) {
  const Vec3 b = scale_blur({1, 1, 2}, 12, 5);
  EXPECT_GT(b.x, b.z);
  EXPECT_NEAR(b.x, b.y, 1e-12);
  // Total sigma L / 2 pi: the blur and the B-spline's own add in quadrature.
  EXPECT_NEAR(b.x * b.x + 0.5, std::pow(12 / (2 * std::numbers::pi), 2), 1e-9);
  EXPECT_EQ(scale_blur({1, 1, 1}, 1, 5).x, 0);  // finer than the B-spline: nothing to do
  DenseGrid g;
  g.size = {30, 20, 20};
  g.values.resize(30 * 20 * 20);
  for (std::size_t i = 0; i < g.values.size(); ++i)
    g.values[i] = 0.25 * static_cast<double>(i % 30);
  const DenseGrid before = g;
  blur_grid(g, {2, 2, 2});
  for (int i = 7; i < 23; ++i) EXPECT_NEAR(g.values[i + 30 * (10 + 20 * 10)], 0.25 * i, 1e-12);
  DenseGrid small = before;
  EXPECT_THROW(blur_grid(small, {20, 0, 0}), Error);
}

// A noisy scan of the ellipsoid (voxels 0.15 apart, noise 3e-4 of a value whose gradient is
// 0.7..2 at the surface): without confidence the noise gives about 30 times the true ridges;
// what the default threshold keeps lies on the true max ridges (the z = 0 ellipse whole), with
// the 4 umbilics and no other. The min ridges' phi slope is within the noise at this sampling
// and most of them are hidden too. A clean scan keeps all 6 ridges: its noise is zero.
// The scan as the CLI reads it: written as a raw file and loaded, isovalue 0.
LoadedSource load_scan(const DenseGrid& g) {
  const test::TempDir tmp;
  SourceSpec spec;
  spec.iso = 0;
  test::write_raw_volume(g, tmp.file("ellipsoid_scan.raw"), spec);
  return load_source(spec);
}

ExtractionResult scan_ridges(const DenseGrid& g, double min_confidence, LoadedSource& source) {
  source = load_scan(g);
  ExtractionOptions o;
  o.min_confidence = min_confidence;
  ExtractionResult r = extract_ridges(source.surface, options_for_source(o, source));
  to_world(r, nullptr, source.world_from_field, std::nullopt);
  return r;
}

TEST(VolumeNoise, ConfidenceKeepsTheTrueRidgesOfANoisyScan) {
  const test::EllipsoidRidges truth(3, 2, 1);
  LoadedSource source;
  const test::EllipsoidMatch clean =
      truth.match(scan_ridges(ellipsoid_volume(0.15, 0, 1), 0.5, source));
  EXPECT_LT(source.noise, 1e-6);
  EXPECT_EQ(clean.ridges, 6u);
  EXPECT_GE(std::min(clean.length_on[0], clean.length_on[1]), 0.99);
  EXPECT_EQ(clean.umbilics_near, 4u);

  const DenseGrid noisy = ellipsoid_volume(0.15, 3e-4, 9);
  const test::EllipsoidMatch every = truth.match(scan_ridges(noisy, 0, source));
  EXPECT_GT(source.noise, 0);
  EXPECT_GE(every.ridges, 150u);
  const test::EllipsoidMatch kept = truth.match(scan_ridges(noisy, 0.5, source));
  EXPECT_LE(kept.ridges, 15u);
  EXPECT_GE(kept.length_on[0], 0.95);
  EXPECT_GE(kept.covered[0], 0.6);
  EXPECT_EQ(kept.umbilics_near, 4u);
  EXPECT_EQ(kept.umbilics_spurious, 0u);
}

// The ellipsoid scanned with ten times that noise: 10 umbilics, all below confidence 0.5 (the
// 4 true ones too), and 67 ridge ends at them. Those ends cut ridges where they pass them; now
// weak umbilics neither end nor start ridges (they are still reported), no ridge ends at one,
// and what the default threshold shows is no less on the true ridges. (The CT head, where
// noise umbilics lie a few voxels apart, is where it shows: README, Volumes.)
TEST(VolumeNoise, NoiseUmbilicsDoNotCutTheTrueRidges) {
  const test::EllipsoidRidges truth(3, 2, 1);
  const LoadedSource source = load_scan(ellipsoid_volume(0.15, 3e-3, 9));
  ExtractionResult r[2];
  test::EllipsoidMatch m[2];
  for (int old = 0; old < 2; ++old) {
    ExtractionOptions o;
    o.min_confidence = 0;  // every ridge and umbilic reported
    if (old) o.ending_umbilic_confidence = 0;
    r[old] = extract_ridges(source.surface, options_for_source(o, source));
    to_world(r[old], nullptr, source.world_from_field, std::nullopt);
    ExtractionResult shown = r[old];
    std::erase_if(shown.ridges, [](const Ridge& x) { return x.confidence < 0.5; });
    std::erase_if(shown.umbilics, [](const Umbilic& u) { return u.confidence < 0.5; });
    m[old] = truth.match(shown);
  }
  // A volume has no input band, so Umbilic::confidence is the noise's alone here (the one the
  // tracer is given umbilics by). The next two hold by the design of extract_ridges; they fail
  // if the tracer is handed every umbilic, or the umbilic stage reads the option.
  std::size_t umbilics_below = 0;
  for (const Umbilic& u : r[0].umbilics) umbilics_below += u.confidence < 0.5;
  std::size_t ends_at_weak[2] = {0, 0};
  for (int old = 0; old < 2; ++old)
    for (const Ridge& x : r[old].ridges)
      for (int e = 0; e < 2; ++e) {
        if (x.ends[e] != EndReason::Umbilic) continue;
        const Vec3 p = e == 0 ? x.points.front() : x.points.back();
        for (const Umbilic& u : r[old].umbilics)
          if (norm(u.position - p) < 1e-9 && u.confidence < 0.5) ++ends_at_weak[old];
      }
  std::printf(
      "noisy scan: %zu umbilics, %zu below 0.5; ridge ends at them %zu (before: %zu); ridges "
      "%zu (before %zu), shown %zu (%zu), true max ridges covered %.3f (%.3f), on the truth "
      "%.3f (%.3f)\n",
      r[0].umbilics.size(), umbilics_below, ends_at_weak[0], ends_at_weak[1], r[0].ridges.size(),
      r[1].ridges.size(), m[0].ridges, m[1].ridges, m[0].covered[0], m[1].covered[0],
      m[0].length_on[0], m[1].length_on[0]);
  EXPECT_EQ(r[0].umbilics.size(), r[1].umbilics.size()) << "the same umbilics are reported";
  EXPECT_GE(umbilics_below, 5u);
  EXPECT_GE(ends_at_weak[1], 20u) << "the weak umbilics ended ridges before";
  EXPECT_EQ(ends_at_weak[0], 0u);
  EXPECT_LT(r[0].ridges.size(), r[1].ridges.size());
  EXPECT_LE(m[0].ridges, m[1].ridges);
  EXPECT_GE(m[0].covered[0], m[1].covered[0] - 0.02);
  EXPECT_GE(m[0].length_on[0], m[1].length_on[0] - 0.02);
}

// A front end that keeps everything for a filter of its own (the add-on: min_confidence 0) and
// asks seeds to stand out by half of what it shows traces what the CLI traces at that filter:
// what it then shows is the CLI's result, ridge for ridge; without seed_confidence it traces
// every seed.
TEST(VolumeNoise, SeedConfidenceTracesWhatTheFilterShows) {
  const LoadedSource source = load_scan(ellipsoid_volume(0.15, 3e-4, 9));
  ExtractionOptions cli, addon, every;
  cli.min_confidence = 0.5;
  addon.seed_confidence = 0.25;
  const ExtractionResult a = extract_ridges(source.surface, options_for_source(cli, source));
  const ExtractionResult b = extract_ridges(source.surface, options_for_source(addon, source));
  const ExtractionResult c = extract_ridges(source.surface, options_for_source(every, source));
  std::vector<double> shown[2];
  for (const Ridge& r : a.ridges) shown[0].push_back(r.length);
  for (const Ridge& r : b.ridges)
    if (r.confidence >= 0.5) shown[1].push_back(r.length);
  std::printf(
      "seed confidence: CLI %zu ridges shown; add-on %zu traced, %zu shown; all seeds %zu\n",
      a.ridges.size(), b.ridges.size(), shown[1].size(), c.ridges.size());
  std::sort(shown[0].begin(), shown[0].end());
  std::sort(shown[1].begin(), shown[1].end());
  EXPECT_EQ(shown[0], shown[1]);
  EXPECT_EQ(b.stats.seeds_below_confidence, a.stats.seeds_below_confidence);
  EXPECT_GT(b.stats.seeds_below_confidence, 0);
  EXPECT_EQ(c.stats.seeds_below_confidence, 0);
  EXPECT_LT(b.ridges.size(), c.ridges.size());
}

// load_source measures the noise at the smoothing's width under --scale: a scan whose noise
// is correlated says so and weighs its ridges against more noise; white noise does not.
TEST(VolumeNoise, ScaledScansMeasureCorrelatedNoiseAtTheSmoothingsWidth) {
  auto load = [](const DenseGrid& g, double scale) {
    const test::TempDir tmp;
    SourceSpec spec;
    spec.iso = 0;
    spec.scale = scale;
    test::write_raw_volume(g, tmp.file("scan.raw"), spec);
    return load_source(spec);
  };
  auto says_correlated = [](const LoadedSource& s) {
    return std::any_of(s.notices.begin(), s.notices.end(), [](const auto& n) {
      return n.find("the noise is correlated") != std::string::npos;
    });
  };
  const DenseGrid white = ellipsoid_volume(0.15, 3e-4, 9);
  DenseGrid correlated = ellipsoid_volume(0.15, 3e-3, 9);
  blur_grid(correlated, {1, 1, 1});
  for (const DenseGrid* g : {&white, static_cast<const DenseGrid*>(&correlated)}) {
    const LoadedSource given = load(*g, 0), scaled = load(*g, 2);
    EXPECT_FALSE(says_correlated(given));
    EXPECT_EQ(says_correlated(scaled), g == &correlated);
    ASSERT_GT(scaled.slope_noise, 0);
  }
}

// The same noise model, to 2 %: what a VDB of a scan and the scan's raw file measure.
void expect_same_noise(const LoadedSource& vdb, const LoadedSource& raw) {
  EXPECT_NEAR(vdb.noise, raw.noise, 0.02 * raw.noise);
  EXPECT_NEAR(vdb.slope_noise, raw.slope_noise, 0.02 * raw.slope_noise);
}

// A fog VDB of the same scan (the add-on's way in) measures the same noise as the raw file.
TEST(VolumeNoise, FogVdbMeasuresTheSameNoiseAsTheRawFile) {
  const DenseGrid noisy = ellipsoid_volume(0.15, 3e-4, 9);
  LoadedSource raw;
  scan_ridges(noisy, 0.5, raw);
  VolumeData volume;
  volume.grid = noisy;
  const test::TempDir tmp;
  write_volume_vdb(volume, tmp.file("ellipsoid_scan.vdb"), "density", false);
  SourceSpec spec;
  spec.path = tmp.file("ellipsoid_scan.vdb");
  spec.iso = 0;
  const LoadedSource vdb = load_source(spec);
  expect_same_noise(vdb, raw);
  EXPECT_NEAR(vdb.feature_scale, raw.feature_scale, 1e-6 * raw.feature_scale);
  // --scale smooths a VDB volume as it does the raw file: the same field near the surface and
  // the same noise model (the blocks of the correlated-noise measure included).
  spec.scale = 1.5;
  const LoadedSource vdb_scaled = load_source(spec);
  SourceSpec raw_spec;
  raw_spec.iso = 0;
  raw_spec.scale = 1.5;
  test::write_raw_volume(noisy, tmp.file("ellipsoid_scan.raw"), raw_spec);
  const LoadedSource raw_scaled = load_source(raw_spec);
  expect_same_noise(vdb_scaled, raw_scaled);
  EXPECT_LT(raw_scaled.slope_noise, 0.5 * raw.slope_noise);  // smoothed: less noise
  for (const Vec3 world : {Vec3{3, 0, 0}, Vec3{0, -2, 0}, Vec3{0, 0, 1}, Vec3{1.5, 1.2, 0.5}}) {
    const FieldJet a =
        vdb_scaled.surface.field->evaluate(vdb_scaled.world_from_field.apply_inverse(world), 2);
    const FieldJet b =
        raw_scaled.surface.field->evaluate(raw_scaled.world_from_field.apply_inverse(world), 2);
    EXPECT_NEAR(a.value(), b.value(), 1e-5) << world.x << " " << world.y << " " << world.z;
    EXPECT_NEAR(norm(a.gradient()), norm(b.gradient()), 1e-4);
  }
}

// An integer VDB (a CT in Hounsfield units, converted by another tool) is data as a float one
// is: its noise weighs its ridges (it had confidence 1, unmeasured, until session 21).
TEST(VolumeNoise, IntegerVdbIsWeighedByItsNoiseToo) {
  DenseGrid scan = ellipsoid_volume(0.15, 3e-4, 9);
  // In units of 1e-4 (rounding adds 0.29 units of white noise to the scan's 3).
  for (double& v : scan.values) v = std::round(v * 1e4);
  const test::TempDir tmp;
  SourceSpec raw_spec;
  raw_spec.iso = 0;
  test::write_raw_volume(scan, tmp.file("scan.raw"), raw_spec);
  const LoadedSource raw = load_source(raw_spec);
  ASSERT_GT(raw.noise, 0);

  openvdb::initialize();
  const auto background = static_cast<std::int32_t>(scan.values.front());  // a corner: outside
  openvdb::Int32Grid::Ptr grid = openvdb::Int32Grid::create(background);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(scan.spacing.x));
  grid->setName("density");
  openvdb::Int32Grid::Accessor acc = grid->getAccessor();
  std::size_t n = 0;
  for (int k = 0; k < scan.size[2]; ++k)
    for (int j = 0; j < scan.size[1]; ++j)
      for (int i = 0; i < scan.size[0]; ++i)
        acc.setValueOn(openvdb::Coord(i, j, k), static_cast<std::int32_t>(scan.values[n++]));
  openvdb::io::File(tmp.file("scan.vdb")).write({grid});
  SourceSpec spec;
  spec.path = tmp.file("scan.vdb");
  spec.iso = 0;
  expect_same_noise(load_source(spec), raw);
}

}  // namespace
}  // namespace ridges
