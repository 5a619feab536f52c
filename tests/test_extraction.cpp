// Ridge extraction against closed forms (ellipsoid, paraboloid, hyperboloid), symmetry (tangle,
// smooth dodecahedron), non-generic surfaces, grids sampled from polynomials, and bad input.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <random>
#include <set>
#include <thread>

#include "ridges/error.hpp"
#include "ridges/extract/extract_ridges.hpp"
#include "ridges/extract/ridge_jet.hpp"
#include "ridges/field/dense_grid.hpp"
#include "ridges/run/settings.hpp"
#include "ridges/run_control.hpp"
#include "ridges/surface/surface_projection.hpp"
#include "support/geometry_support.hpp"

namespace ridges {
namespace {

using test::Ellipsoid;

// Body frame <-> world frame of a rotated ellipsoid.
struct Frame : test::Rotation {
  Vec3 to_world(Vec3 v) const { return apply(v); }
  Vec3 to_body(Vec3 v) const { return apply_inverse(v); }
};

Frame random_frame(std::mt19937_64& rng) {
  return {test::random_rotation(rng)};
}

// Perimeter of the ellipse with semi-axes p, q (periodic trapezoid rule: spectrally accurate).
double ellipse_perimeter(double p, double q) {
  const int n = 4096;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    sum += std::hypot(p * std::sin(t), q * std::cos(t));
  }
  return sum * 2 * M_PI / n;
}

// Every point on the surface and on a ridge, checked without the tracer: |f - iso| / |grad f|
// and |phi_i| / |grad_S phi_i| with the surface gradient of phi from central differences along
// both principal directions.
void expect_points_meet_tolerance(const Surface& s, const ExtractionResult& r, double tolerance) {
  const double diagonal = s.field->domain().diagonal();
  const double h = 1e-5 * diagonal;
  int checked = 0;
  for (const Ridge& ridge : r.ridges)
    for (std::size_t i = 0; i < ridge.points.size(); i += 7) {
      const Vec3 p = ridge.points[i];
      const FieldJet j = s.field->evaluate(p, 1);
      EXPECT_LT(std::abs(j.value() - s.iso) / norm(j.gradient()), 1e-9 * diagonal);
      EXPECT_LE(ridge.residual[i], tolerance);
      if (ridge.k1[i] == ridge.k2[i]) continue;  // an umbilic end point
      const MongeJet m = monge_jet_at(s, p);
      const bool max = ridge.curvature == Curvature::Max;
      const Vec3 t = max ? m.t1 : m.t2;
      const double phi = max ? m.phi1 : m.phi2;
      double g[2];
      const Vec3 dirs[2] = {m.t1, m.t2};
      if (!s.field->domain().contains(p, -10 * h)) continue;  // no room for the differences
      for (int d = 0; d < 2; ++d) {
        const Vec3 qp = project_to_surface(s, p + h * dirs[d]);
        const Vec3 qm = project_to_surface(s, p - h * dirs[d]);
        const MongeJet mp = monge_jet_at(s, qp), mm = monge_jet_at(s, qm);
        auto phi_at = [&](const MongeJet& mq) {
          const Vec3 tq = max ? mq.t1 : mq.t2;
          return (max ? mq.phi1 : mq.phi2) * (dot(tq, t) < 0 ? -1 : 1);
        };
        g[d] = (phi_at(mp) - phi_at(mm)) / (2 * h);
      }
      const double residual = std::abs(phi) / std::hypot(g[0], g[1]) / diagonal;
      EXPECT_LE(residual, 2 * tolerance) << "point " << p.x << " " << p.y << " " << p.z;
      ++checked;
    }
  EXPECT_GT(checked, 10);
}

void check_ellipsoid(const Frame& frame, const Box& box = {{-3.3, -3.3, -3.3}, {3.3, 3.3, 3.3}},
                     const ExtractionOptions& options = {}, double length_tolerance = 1e-4) {
  const Ellipsoid e{3, 2, 1};
  const double a = e.a, b = e.b, c = e.c;
  const Surface s = test::polynomial_surface(test::rotated_ellipsoid_text(e, frame), box);
  const ExtractionResult r = extract_ridges(s, options);

  // Exactly 4 umbilics at the closed form, lemons with one ridge.
  const double ux = a * std::sqrt((a * a - b * b) / (a * a - c * c));
  const double uz = c * std::sqrt((b * b - c * c) / (a * a - c * c));
  ASSERT_EQ(r.umbilics.size(), 4u);
  for (const Umbilic& u : r.umbilics) {
    const Vec3 p = frame.to_body(u.position);
    EXPECT_NEAR(std::abs(p.x), ux, 1e-6);
    EXPECT_NEAR(p.y, 0, 1e-6);
    EXPECT_NEAR(std::abs(p.z), uz, 1e-6);
    EXPECT_EQ(u.kind, UmbilicKind::Lemon);
    EXPECT_EQ(u.index, 0.5);
    EXPECT_EQ(u.ridges, 1);
    EXPECT_NEAR(u.k, a * c / (b * b * b), 1e-9);
  }

  // Each ridge lies in one principal plane; its points' curvatures and classes follow
  // DESIGN.md section 4; ridges close or end at umbilics; lengths add up to the perimeters.
  double plane_length[3] = {0, 0, 0};
  for (const Ridge& ridge : r.ridges) {
    int plane = -1;
    for (int axis = 0; axis < 3; ++axis) {
      double worst = 0;
      for (const Vec3& p : ridge.points) worst = std::max(worst, std::abs(frame.to_body(p)[axis]));
      if (worst < 1e-6) plane = axis;
    }
    ASSERT_GE(plane, 0) << "a ridge off the principal planes";
    plane_length[plane] += ridge.length;
    for (int end = 0; end < 2; ++end)
      EXPECT_TRUE(ridge.ends[end] == EndReason::Closed || ridge.ends[end] == EndReason::Umbilic);
    EXPECT_EQ(ridge.closed, ridge.ends[0] == EndReason::Closed);
    for (std::size_t i = 0; i < ridge.points.size(); ++i) {
      const Vec3 p = frame.to_body(ridge.points[i]);
      const double K = e.gaussian_curvature(p), H = e.mean_curvature(p);
      EXPECT_NEAR(ridge.k1[i] * ridge.k2[i], K, 1e-9);
      EXPECT_NEAR(0.5 * (ridge.k1[i] + ridge.k2[i]), H, 1e-9);
      if (ridge.k1[i] == ridge.k2[i]) continue;  // umbilic end point
      if (plane == 2) {                          // z = 0: max crest
        EXPECT_EQ(ridge.curvature, Curvature::Max);
        EXPECT_EQ(ridge.point_class[i], PointClass::Crest);
      } else if (plane == 0) {  // x = 0: min ridge, elliptic, not a crest
        EXPECT_EQ(ridge.curvature, Curvature::Min);
        EXPECT_EQ(ridge.point_class[i], PointClass::Elliptic);
      } else {  // y = 0: hyperbolic, min through (+-a,0,0), max through (0,0,+-c)
        EXPECT_EQ(ridge.point_class[i], PointClass::Hyperbolic);
        EXPECT_EQ(ridge.curvature, std::abs(p.x) > ux ? Curvature::Min : Curvature::Max);
      }
    }
  }
  EXPECT_NEAR(plane_length[2] / ellipse_perimeter(a, b), 1.0, length_tolerance);
  EXPECT_NEAR(plane_length[0] / ellipse_perimeter(b, c), 1.0, length_tolerance);
  EXPECT_NEAR(plane_length[1] / ellipse_perimeter(a, c), 1.0, length_tolerance);
  EXPECT_EQ(r.ridges.size(), 6u);  // two closed ellipses and four arcs between umbilics
  expect_points_meet_tolerance(s, r, options.tolerance);
}

TEST(Extraction, EllipsoidMatchesTheClosedForm) {
  check_ellipsoid(Frame{});
}

TEST(Extraction, RotatedEllipsoidMatchesTheClosedForm) {
  std::mt19937_64 rng(31);
  for (int i = 0; i < 2; ++i) check_ellipsoid(random_frame(rng));
}

// Automatic seed spacing and steps follow the surface, not the box: in a box 10 and 100 times its
// size, away from the box's centre, the ellipsoid keeps its 6 ridges and 4 umbilics (seeds at
// the box's diagonal / 96 found 4 ridges at 10x and none at 100x). Tolerance is relative to the
// box's diagonal (DESIGN.md): it is scaled to ask for the same accuracy. Steps follow 3 times the
// surface's extent (the tight box gives them 1.1 times): the polylines' chords shorten the
// perimeters by up to 1.6e-4 instead of 1e-4.
TEST(Extraction, EllipsoidInABoxFarLargerThanItKeepsItsRidges) {
  for (double k : {10.0, 100.0}) {
    SCOPED_TRACE(k);
    const Box box{{-1.2 * k, -2.5 * k, -0.4 * k}, {3.3 * k, 2.2 * k, 1.1 * k}};
    ExtractionOptions options;
    options.tolerance = 1e-6 / k;
    check_ellipsoid(Frame{}, box, options, 3e-4);
  }
}

TEST(Extraction, EllipticParaboloidUmbilics) {
  // 2z = x^2/p + y^2/q, p > q: umbilics at (0, +-sqrt(q(p-q)), (p-q)/2).
  const double p = 2, q = 1;
  const Surface s = test::polynomial_surface("x^2/2+y^2-2*z", Box{{-2, -2, -0.5}, {2, 2, 3}});
  const ExtractionResult r = extract_ridges(s);
  ASSERT_EQ(r.umbilics.size(), 2u);
  for (const Umbilic& u : r.umbilics) {
    EXPECT_NEAR(u.position.x, 0, 1e-6);
    EXPECT_NEAR(std::abs(u.position.y), std::sqrt(q * (p - q)), 1e-6);
    EXPECT_NEAR(u.position.z, (p - q) / 2, 1e-6);
  }
  // The surface leaves the box: some ridges end at the boundary, near it.
  int boundary_ends = 0;
  const Box d = s.field->domain();
  for (const Ridge& ridge : r.ridges)
    for (int end = 0; end < 2; ++end)
      if (ridge.ends[end] == EndReason::Boundary) {
        ++boundary_ends;
        const Vec3 p_end = end == 0 ? ridge.points.front() : ridge.points.back();
        double gap = INFINITY;
        for (int axis = 0; axis < 3; ++axis)
          gap = std::min({gap, p_end[axis] - d.lo[axis], d.hi[axis] - p_end[axis]});
        EXPECT_LT(gap, 1e-3 * d.diagonal());
      }
  EXPECT_GT(boundary_ends, 0);
  expect_points_meet_tolerance(s, r, 1e-6);
}

TEST(Extraction, HyperboloidOfTwoSheetsUmbilics) {
  // x^2/a^2 - y^2/b^2 - z^2/c^2 = 1, b > c: (+-a sqrt((a^2+b^2)/(a^2+c^2)), 0,
  // +-c sqrt((b^2-c^2)/(a^2+c^2))).
  const double a = 2, b = 3, c = 1;
  const Surface s = test::polynomial_surface("x^2/4-y^2/9-z^2-1", Box{{-6, -4, -3}, {6, 4, 3}});
  const ExtractionResult r = extract_ridges(s);
  ASSERT_EQ(r.umbilics.size(), 4u);
  for (const Umbilic& u : r.umbilics) {
    EXPECT_NEAR(std::abs(u.position.x), a * std::sqrt((a * a + b * b) / (a * a + c * c)), 1e-6);
    EXPECT_NEAR(u.position.y, 0, 1e-6);
    EXPECT_NEAR(std::abs(u.position.z), c * std::sqrt((b * b - c * c) / (a * a + c * c)), 1e-6);
  }
}

TEST(Extraction, HyperboloidOfOneSheetHasNoUmbilics) {
  const Surface s = test::polynomial_surface("x^2/4+y^2/9-z^2-1", Box{{-5, -6, -2}, {5, 6, 2}});
  const ExtractionResult r = extract_ridges(s);
  EXPECT_EQ(r.umbilics.size(), 0u);
}

// A symmetry of the surface maps the umbilics found, each to another found umbilic of the same
// kind. The tangle has the full group of the cube; the smooth dodecahedron the pyritohedral group
// (sign changes and cyclic permutations of x, y, z).
void expect_symmetric(const ExtractionResult& r, bool full_cube) {
  ASSERT_FALSE(r.umbilics.empty());
  for (const Umbilic& u : r.umbilics) {
    const Vec3 p = u.position;
    std::vector<Vec3> images = {{-p.x, p.y, p.z}, {p.x, -p.y, p.z}, {p.y, p.z, p.x}};
    if (full_cube) images.push_back({p.y, p.x, p.z});
    for (const Vec3& q : images) {
      bool found = false;
      for (const Umbilic& v : r.umbilics)
        found |= norm(v.position - q) < 1e-6 && v.kind == u.kind && v.ridges == u.ridges;
      EXPECT_TRUE(found) << "no image of umbilic " << p.x << " " << p.y << " " << p.z;
    }
  }
}

TEST(Extraction, TangleIsConnectedAndSymmetric) {
  const Surface s =
      test::polynomial_surface("x^4-5*x^2+y^4-5*y^2+z^4-5*z^2+11.8", Box{{-3, -3, -3}, {3, 3, 3}});
  const ExtractionResult r = extract_ridges(s);
  expect_symmetric(r, true);
  for (const Ridge& ridge : r.ridges)
    for (int end = 0; end < 2; ++end)
      EXPECT_TRUE(ridge.ends[end] == EndReason::Closed || ridge.ends[end] == EndReason::Umbilic ||
                  ridge.ends[end] == EndReason::Junction)
          << to_string(ridge.ends[end]);
  // Each ridge is traced once: no point comes back near another of the same ridge more than 32
  // points away along it (cyclically for closed ones). A loop whose trace ended a step short of
  // its start, as a junction with itself, used to be traced round again by the backward half.
  for (const Ridge& ridge : r.ridges) {
    const std::size_t n = ridge.points.size() - (ridge.closed ? 1 : 0);
    std::size_t repeats = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j + 32 < i; ++j)
        if ((!ridge.closed || n - (i - j) > 32) && norm(ridge.points[i] - ridge.points[j]) < 1e-3)
          ++repeats;
    EXPECT_EQ(repeats, 0u) << "a ridge of length " << ridge.length << " runs over itself";
  }
  expect_points_meet_tolerance(s, r, 1e-6);
}

TEST(Extraction, SmoothDodecahedronIsSymmetricWithAllRidgeTypes) {
  const Surface s = test::polynomial_surface("x^6+y^6+z^6+20*(x^4*y^2+y^4*z^2+z^4*x^2)-1",
                                             Box{{-1.2, -1.2, -1.2}, {1.2, 1.2, 1.2}});
  const ExtractionResult r = extract_ridges(s);
  expect_symmetric(r, false);
  std::set<std::pair<Curvature, PointClass>> types;
  for (const Ridge& ridge : r.ridges)
    for (PointClass c : ridge.point_class) types.insert({ridge.curvature, c});
  // Crests, elliptic and hyperbolic ridges (paper Fig. 6c). A max ridge point that is elliptic
  // but not a crest needs |k2| > |k1|, which this surface never has (k1 > 0 > k2 > -k1).
  for (auto type : {std::pair{Curvature::Max, PointClass::Crest},
                    std::pair{Curvature::Max, PointClass::Hyperbolic},
                    std::pair{Curvature::Min, PointClass::Crest},
                    std::pair{Curvature::Min, PointClass::Elliptic},
                    std::pair{Curvature::Min, PointClass::Hyperbolic}})
    EXPECT_TRUE(types.count(type)) << to_string(type.first) << " " << to_string(type.second);
  for (const Ridge& ridge : r.ridges)
    for (std::size_t i = 0; i < ridge.points.size(); ++i)
      if (ridge.curvature == Curvature::Max && ridge.point_class[i] == PointClass::Elliptic) {
        EXPECT_GT(std::abs(ridge.k2[i]), std::abs(ridge.k1[i]));
      }
  expect_points_meet_tolerance(s, r, 1e-6);
}

TEST(Extraction, SphereAndTorusAreReportedNonGeneric) {
  struct Case {
    const char* text;
    Box box;
  } cases[] = {{"x^2+y^2+z^2-1", Box{{-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5}}},
               {"(x^2+y^2+z^2+4-0.25)^2-16*(x^2+y^2)", Box{{-3, -3, -1}, {3, 3, 1}}}};
  for (const Case& c : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    const ExtractionResult r = extract_ridges(test::polynomial_surface(c.text, c.box));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(r.stats.non_generic) << c.text;
    EXPECT_FALSE(r.stats.notes.empty());
    // Quick because no seed is traced: the sampling alone decides (timings are for bench/).
    EXPECT_LE(r.ridges.size(), 4u) << c.text;
    EXPECT_EQ(r.stats.seeds.count("crossing") ? r.stats.seeds.at("crossing") : 0, 0) << c.text;
    EXPECT_LT(seconds, 120.0) << "hang guard";
  }
}

TEST(Extraction, GridSampledFromAPolynomialConvergesToItsRidges) {
  // The ellipsoid sampled on grids: its ridges approach the polynomial's as the spacing shrinks.
  const Ellipsoid e{3, 2, 1};
  const Surface exact =
      test::polynomial_surface(e.polynomial(), Box{{-3.5, -2.5, -1.5}, {3.5, 2.5, 1.5}});
  const ExtractionResult reference = extract_ridges(exact);
  auto distance_to_reference = [&](Vec3 p, Curvature c) {
    double best = INFINITY;
    for (const Ridge& r : reference.ridges) {
      if (r.curvature != c) continue;
      for (std::size_t i = 0; i + 1 < r.points.size(); ++i) {
        const Vec3 a = r.points[i], ab = r.points[i + 1] - a;
        const double t = std::clamp(dot(p - a, ab) / std::max(dot(ab, ab), 1e-300), 0.0, 1.0);
        best = std::min(best, norm(p - (a + t * ab)));
      }
    }
    return best;
  };
  double worst[2] = {0, 0};
  const double spacings[2] = {0.2, 0.1};
  for (int g = 0; g < 2; ++g) {
    const double h = spacings[g];
    // Wide enough that the surface is far from the clamped ends of the knot vectors.
    const Vec3 half{4.6, 3.6, 2.6};
    DenseGrid grid;
    for (int a = 0; a < 3; ++a) grid.size[a] = static_cast<int>(std::lround(2 * half[a] / h)) + 1;
    grid.spacing = {h, h, h};
    grid.origin = -1.0 * half;
    const Polynomial f = parse_polynomial(e.polynomial());
    for (int k = 0; k < grid.size[2]; ++k)
      for (int j = 0; j < grid.size[1]; ++j)
        for (int i = 0; i < grid.size[0]; ++i)
          grid.values.push_back(f(grid.origin + Vec3{i * h, j * h, k * h}));
    const Surface s{std::make_shared<BSplineField>(make_grid_field(grid)), 0.0, Interior::Below};
    const ExtractionResult r = extract_ridges(s);
    EXPECT_EQ(r.umbilics.size(), 4u);
    int points = 0;
    for (const Ridge& ridge : r.ridges)
      for (std::size_t i = 0; i < ridge.points.size(); i += 5, ++points)
        worst[g] = std::max(worst[g], distance_to_reference(ridge.points[i], ridge.curvature));
    EXPECT_GT(points, 100);
    std::printf("grid spacing %.2f: ridges within %.2e of the polynomial's\n", h, worst[g]);
  }
  EXPECT_LT(worst[0], 0.05);
  EXPECT_LT(worst[1], 0.6 * worst[0]);
}

TEST(Extraction, BadInputIsRefusedClearly) {
  const Surface s = test::polynomial_surface("x^2+y^2+z^2-1", Box{{-2, -2, -2}, {2, 2, 2}}, 100.0);
  try {
    extract_ridges(s);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no surface at this isovalue"), std::string::npos);
  }
  const Surface ok = test::polynomial_surface("x^2/4+y^2+z^2-1", Box{{-3, -2, -2}, {3, 2, 2}});
  // Options are checked once for every front end (run/settings.hpp).
  ExtractionOptions bad;
  bad.tolerance = 0;
  EXPECT_THROW(validate_extraction_options(bad), Error);
  bad = {};
  bad.max_ridges = bad.min_ridges = false;
  EXPECT_THROW(validate_extraction_options(bad), Error);
  bad = {};
  bad.max_turn = NAN;
  EXPECT_THROW(validate_extraction_options(bad), Error);
  EXPECT_NO_THROW(validate_extraction_options(ExtractionOptions{}));
}

TEST(Extraction, ZeroGradientOnTheSurfaceIsSkippedAndCounted) {
  // (x^2 + y^2 + z^2 - 1)^3 = 0 is the unit sphere, but grad f vanishes on all of it.
  const Surface s =
      test::polynomial_surface("(x^2+y^2+z^2-1)^3", Box{{-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5}});
  ExtractionResult r;
  ASSERT_NO_THROW(r = extract_ridges(s));
  EXPECT_GT(r.stats.surface_samples, 100);
  EXPECT_EQ(r.stats.zero_gradient_samples, r.stats.surface_samples);
  EXPECT_TRUE(r.ridges.empty());
  bool noted = false;
  for (const std::string& n : r.stats.notes) noted |= n.find("zero gradient") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(Extraction, CancelReturnsPromptlyWithoutAResult) {
  const Surface s = test::polynomial_surface("x^6+y^6+z^6+20*(x^4*y^2+y^4*z^2+z^4*x^2)-1",
                                             Box{{-1.2, -1.2, -1.2}, {1.2, 1.2, 1.2}});
  std::atomic<bool> cancel{false};
  ExtractionOptions o;
  o.seed_spacing = 1.0 / 300;  // long enough to be cancelled mid-run
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    cancel = true;
  });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(extract_ridges(s, o, RunControl(&cancel, nullptr)), Cancelled);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stopper.join();
  EXPECT_LT(seconds, 3.0);  // the uncancelled run takes minutes
}

}  // namespace
}  // namespace ridges
