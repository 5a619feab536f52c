// Open meshes: the generalised winding number against its exact sum and its closed-form values
// (1 inside, 0 outside), and the mesh path on a meshed ellipsoid with a hole against the
// ellipsoid's closed-form ridges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "ridges/extract/extract_ridges.hpp"
#include "ridges/extract/input_proximity.hpp"
#include "ridges/fit/winding_number.hpp"
#include "ridges/readers/mesh_files.hpp"
#include "ridges/readers/mesh_source.hpp"
#include "ridges/run/extraction_run.hpp"
#include "ridges/run/placement.hpp"
#include "support/ellipsoid_ridges.hpp"
#include "support/geometry_support.hpp"
#include "support/meshed_surfaces.hpp"
#include "support/ridge_agreement.hpp"
#include "support/turned_mesh.hpp"

namespace ridges {
namespace {

using test::triangles_of;

// The ellipsoid without the triangles whose centroid lies within `radius` of `centre`.
TriangleMesh with_hole(const TriangleMesh& m, Vec3 centre, double radius) {
  TriangleMesh out;
  out.xyz = m.xyz;
  const std::vector<Vec3> v = vertices_of(m);
  for (const auto& t : triangles_of(m)) {
    const Vec3 c = (1.0 / 3) * (v[t[0]] + v[t[1]] + v[t[2]]);
    if (norm(c - centre) < radius) continue;
    out.faces.insert(out.faces.end(), t.begin(), t.end());
  }
  return out;
}

double ellipsoid_level(Vec3 p) {
  return p.x * p.x / 9 + p.y * p.y / 4 + p.z * p.z;
}

TEST(WindingNumber, ClosedMeshIsOneInsideAndZeroOutside) {
  const TriangleMesh mesh = test::meshed_ellipsoid(3, 2, 1, 50);
  const WindingNumber w(vertices_of(mesh), triangles_of(mesh));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int inside = 0, outside = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 p{3.5 * u(rng), 2.5 * u(rng), 1.5 * u(rng)};
    const double level = ellipsoid_level(p);
    if (std::abs(level - 1) < 0.1) continue;  // the mesh is not on the ellipsoid exactly
    const double exact = w.exact(p);
    EXPECT_NEAR(exact, level < 1 ? 1.0 : 0.0, 1e-9) << p.x << " " << p.y << " " << p.z;
    EXPECT_NEAR(w.at(p), exact, 1.5e-2) << p.x << " " << p.y << " " << p.z;
    ++(level < 1 ? inside : outside);
  }
  EXPECT_GT(inside, 50);
  EXPECT_GT(outside, 50);
}

TEST(WindingNumber, JumpsByOneAcrossAnOpenMeshAndIsHalfInItsHole) {
  // The ellipsoid's end beyond x = 2.7 cut off (by whole triangles: the rim is jagged).
  TriangleMesh mesh = test::meshed_ellipsoid(3, 2, 1, 50);
  const std::vector<Vec3> v = vertices_of(mesh);
  TriangleMesh open;
  open.xyz = mesh.xyz;
  for (const auto& t : triangles_of(mesh))
    if (v[t[0]].x + v[t[1]].x + v[t[2]].x < 3 * 2.7)
      open.faces.insert(open.faces.end(), t.begin(), t.end());
  const WindingNumber w(vertices_of(open), triangles_of(open));
  // Across the surface far from the hole: 1 just inside, 0 just outside.
  for (const Vec3 p : {Vec3{0, 0, 1}, Vec3{0, 2, 0}, Vec3{-3, 0, 0}}) {
    EXPECT_NEAR(w.at(0.95 * p), 1.0, 0.02);
    EXPECT_NEAR(w.at(1.05 * p), 0.0, 0.02);
  }
  // On the disc that closes the hole the closed mesh's number is 1/2 and the disc's own is 0
  // (edge-on), so the open mesh's is 1/2 there: the cap its 1/2 level draws.
  EXPECT_NEAR(w.at({2.7, 0, 0}), 0.5, 0.05);
  EXPECT_NEAR(w.at({2.7, 0.1, 0.05}), 0.5, 0.05);
  // Through the hole it falls smoothly from inside to outside (about 1/(the hole's radius)).
  EXPECT_GT(w.at({2.6, 0, 0}), w.at({2.7, 0, 0}) + 0.04);
  EXPECT_LT(w.at({2.8, 0, 0}), w.at({2.7, 0, 0}) - 0.04);
}

TEST(MeshFit, OpenMeshedEllipsoidGetsAnInsideAndItsRidges) {
  const test::EllipsoidRidges truth(3, 2, 1);
  // A hole off the three principal planes (0.86 from each), 3 % of the diagonal across.
  const Vec3 centre = (1 / std::sqrt(ellipsoid_level({1, 1, 1}))) * Vec3{1, 1, 1};
  const TriangleMesh mesh = with_hole(test::meshed_ellipsoid(3, 2, 1, 100), centre, 0.12);
  const LoadedSource src = mesh_to_surface(mesh, SourceSpec{});
  const bool said_open = std::any_of(src.notices.begin(), src.notices.end(), [](const auto& n) {
    return n.find("winding number") != std::string::npos;
  });
  EXPECT_TRUE(said_open) << "the open mesh should be closed by its winding number";
  ExtractionOptions o;  // min_confidence 0: nothing hidden
  ExtractionResult r = extract_ridges(src.surface, options_for_source(o, src));
  to_world(r, nullptr, src.world_from_field, std::nullopt);
  const test::EllipsoidMatch m = truth.match(r);
  std::printf(
      "open meshed ellipsoid: %zu ridges, on the truth max %.3f min %.3f, covered max %.3f "
      "min %.3f, umbilics %zu near %zu spurious\n",
      m.ridges, m.length_on[0], m.length_on[1], m.covered[0], m.covered[1], m.umbilics_near,
      m.umbilics_spurious);
  EXPECT_LE(m.ridges, 10u);  // measured 6: max 1.0 / 1.0, min 0.93 on the truth, 0.96 covered
  EXPECT_GE(m.length_on[0], 0.95) << "max ridges";
  EXPECT_GE(m.covered[0], 0.95) << "max ridges";
  EXPECT_GE(m.length_on[1], 0.9) << "min ridges";
  EXPECT_EQ(m.umbilics_near, 4u);
  EXPECT_EQ(m.umbilics_spurious, 0u);
}

TEST(MeshFit, OpenMeshWoundBothWaysFallsBackToAShellAndSaysWhy) {
  TriangleMesh mesh = with_hole(test::meshed_ellipsoid(3, 2, 1, 40), {3, 0, 0}, 0.5);
  const std::vector<Vec3> v = vertices_of(mesh);
  for (std::size_t f = 0; f < mesh.faces.size(); f += 3)
    if (v[mesh.faces[f]].y > 0) std::swap(mesh.faces[f + 1], mesh.faces[f + 2]);
  const LoadedSource src = mesh_to_surface(mesh, SourceSpec{});
  const bool said = std::any_of(src.notices.begin(), src.notices.end(), [](const auto& n) {
    return n.find("wound against") != std::string::npos;
  });
  EXPECT_TRUE(said);
}

// A vertex no triangle uses (Blender meshes may have loose ones) would count in the model's size
// and frame, so in its feature scale: it is dropped, and a notice says so.
TEST(MeshFit, LooseVerticesAreIgnored) {
  const TriangleMesh mesh = test::meshed_ellipsoid(3, 2, 1, 40);
  TriangleMesh loose = mesh;
  loose.xyz.insert(loose.xyz.end(), {100.0f, -50.0f, 20.0f});
  const LoadedSource a = mesh_to_surface(mesh, SourceSpec{}),
                     b = mesh_to_surface(loose, SourceSpec{});
  EXPECT_EQ(a.feature_scale, b.feature_scale);
  EXPECT_EQ(a.noise, b.noise);
  EXPECT_TRUE(std::any_of(b.notices.begin(), b.notices.end(),
                          [](const auto& n) { return n.find("loose") != std::string::npos; }));
  EXPECT_FALSE(std::any_of(a.notices.begin(), a.notices.end(),
                           [](const auto& n) { return n.find("loose") != std::string::npos; }));
}

// A mesh through the C ABI comes as the program holds it: split at seams and hard edges (every
// triangle its own corners here). Its vertices are welded as files' are, so it is closed, with the
// field of the welded mesh.
TEST(MeshFit, SplitVerticesAreWelded) {
  const TriangleMesh mesh = test::meshed_ellipsoid(3, 2, 1, 40);
  TriangleMesh split;
  for (std::int32_t v : mesh.faces) {
    split.xyz.insert(split.xyz.end(), mesh.xyz.begin() + 3 * v, mesh.xyz.begin() + 3 * v + 3);
    split.faces.push_back(static_cast<std::int32_t>(split.faces.size()));
  }
  const LoadedSource a = mesh_to_surface(mesh, SourceSpec{}),
                     b = mesh_to_surface(split, SourceSpec{});
  // The same up to the order of sums: the welded vertices are numbered as the triangles use them.
  EXPECT_NEAR(a.feature_scale, b.feature_scale, 1e-9 * a.feature_scale);
  EXPECT_NEAR(a.noise, b.noise, 1e-9 * a.noise);
  EXPECT_FALSE(std::any_of(b.notices.begin(), b.notices.end(), [](const auto& n) {
    return n.find("open") != std::string::npos || n.find("loose") != std::string::npos;
  }));
  ASSERT_TRUE(b.input);
  EXPECT_EQ(b.input->boundary_edges(), 0u);
}

// A flat sheet (Blender's Plane, Grid, a scan of one side) is wound consistently but encloses
// nothing. It fell back to a shell around it, with 3,164 ridges on Blender's Plane and the notice
// that its triangles were misoriented (a new user's trial, session 21). Its sides are now told
// apart at its own winding-number level (0 on a plane), and a plane is flat: nothing to show.
TEST(MeshFit, AFlatSheetIsFittedSaysItEnclosesNothingAndHasNoRidges) {
  TriangleMesh mesh;
  constexpr int n = 8;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) mesh.xyz.insert(mesh.xyz.end(), {float(i) / n, float(j) / n, 0});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      mesh.faces.insert(mesh.faces.end(), {a, b, d, a, d, c});
    }
  const LoadedSource src = mesh_to_surface(mesh, SourceSpec{});
  auto said = [&](const char* text) {
    return std::any_of(src.notices.begin(), src.notices.end(),
                       [&](const auto& s) { return s.find(text) != std::string::npos; });
  };
  EXPECT_TRUE(said("open sheet"));
  EXPECT_TRUE(said("encloses nothing"));
  EXPECT_FALSE(said("wound against"));
  EXPECT_FALSE(said("shell"));
  ASSERT_TRUE(src.input);
  EXPECT_EQ(src.input->boundary_edges(), 4u * n);
  ExtractionOptions o;  // min_confidence 0: nothing hidden
  ExtractionResult r = extract_ridges(src.surface, options_for_source(o, src));
  EXPECT_EQ(r.ridges.size(), 0u);
  EXPECT_EQ(r.umbilics.size(), 0u);
  // Its note says it is flat (it said every point lies on a max ridge).
  EXPECT_TRUE(std::any_of(r.stats.notes.begin(), r.stats.notes.end(),
                          [](const auto& note) { return note.find("flat") != std::string::npos; }));
}

// A piece of a surface with known ridges, open (a scan of one side): the meshed ellipsoid's end
// beyond x = 1.2. The fit continues it past its rim, where its surface is not the mesh's; there,
// and within the input's radius of the rim, ridges have confidence 0. Before, this cap fell back
// to a shell (36 ridges with the sheet's level but no rim band: 20 spurious along the rim).
TEST(MeshFit, AnOpenCapOfTheEllipsoidGetsItsClosedFormRidges) {
  const test::EllipsoidRidges truth(3, 2, 1);
  const TriangleMesh whole = test::meshed_ellipsoid(3, 2, 1, 100);
  const std::vector<Vec3> v = vertices_of(whole);
  TriangleMesh cap;
  cap.xyz = whole.xyz;
  for (const auto& t : triangles_of(whole))
    if (v[t[0]].x > 1.2 && v[t[1]].x > 1.2 && v[t[2]].x > 1.2)
      cap.faces.insert(cap.faces.end(), t.begin(), t.end());
  const LoadedSource src = mesh_to_surface(cap, SourceSpec{});
  EXPECT_TRUE(std::any_of(src.notices.begin(), src.notices.end(),
                          [](const auto& n) { return n.find("open sheet") != std::string::npos; }));
  ExtractionOptions o;
  o.min_confidence = 0.5;  // the CLI's default
  ExtractionResult r = extract_ridges(src.surface, options_for_source(o, src));
  to_world(r, nullptr, src.world_from_field, std::nullopt);
  // Away from the rim by half a feature scale, every closed-form ridge and umbilic is to be found.
  const double inner = 1.2 + 0.5 * src.feature_scale;
  const test::EllipsoidMatch m = truth.match(r, 0.005 * truth.diagonal(), 0.01 * truth.diagonal(),
                                             [inner](Vec3 p) { return p.x > inner; });
  std::printf(
      "ellipsoid cap (x > 1.2): %zu ridges, on the truth max %.3f min %.3f, covered beyond x = "
      "%.2f max %.3f min %.3f, umbilics %zu near %zu spurious\n",
      m.ridges, m.length_on[0], m.length_on[1], inner, m.covered[0], m.covered[1], m.umbilics_near,
      m.umbilics_spurious);
  EXPECT_LE(m.ridges, 8u);  // measured 4: the z = 0 arc, two y = 0 arcs, the tip's min arc
  EXPECT_GE(m.length_on[0], 0.95) << "max ridges";
  EXPECT_GE(m.length_on[1], 0.95) << "min ridges";
  EXPECT_GE(m.covered[0], 0.95) << "max ridges";
  EXPECT_GE(m.covered[1], 0.95) << "min ridges";
  EXPECT_EQ(m.umbilics_near, 2u);
  EXPECT_EQ(m.umbilics_spurious, 0u);
  // Convex as its triangles face: k2 > 0 on every ridge point.
  for (const Ridge& ridge : r.ridges)
    for (double k : ridge.k2) EXPECT_GT(k, 0);

  // The same cap wound the other way is the inside of a bowl: its outside is where the file's
  // normals point, so it is concave, its curvatures are the negated ones and its max and min
  // ridges trade places. (The sign was taken from the volume about the origin, which made every
  // sheet convex.)
  TriangleMesh bowl = cap;
  for (std::size_t f = 0; f < bowl.faces.size(); f += 3)
    std::swap(bowl.faces[f + 1], bowl.faces[f + 2]);
  const LoadedSource inside = mesh_to_surface(bowl, SourceSpec{});
  ExtractionResult rb = extract_ridges(inside.surface, options_for_source(o, inside));
  to_world(rb, nullptr, inside.world_from_field, std::nullopt);
  std::size_t max_ridges[2] = {0, 0};
  for (const Ridge& ridge : r.ridges) max_ridges[0] += ridge.curvature == Curvature::Max;
  for (const Ridge& ridge : rb.ridges) {
    max_ridges[1] += ridge.curvature == Curvature::Max;
    for (double k : ridge.k1) EXPECT_LT(k, 0);
  }
  EXPECT_EQ(rb.ridges.size(), r.ridges.size());
  EXPECT_EQ(max_ridges[1], r.ridges.size() - max_ridges[0]);
  EXPECT_EQ(rb.umbilics.size(), 2u);
}

// A terrain: the height field z = h(x, y) of a polynomial, sampled on an n x n grid over
// [-1.4, 1.4]^2 (vertices on the surface, flat triangles, as a DEM is meshed), against the
// exact ridges of z - h = 0 (the polynomial path). A sheet encloses nothing, so its typical
// curvature (what the noise's feature scale is measured against) comes from the umbrella, not
// from area / volume: its volume about its centre is 0 here, and the scale was 3 edges, where
// the facets' noise hid the true ridges (confidence 0.02-0.2) behind 36-123 spurious ones with
// 2-16 % of their length on the truth.
constexpr const char* kTerrain = "z-0.3*(2*x-4/3*x^3)*(1-1.125*y^2)";
constexpr double kTerrainHalf = 1.4;

TriangleMesh terrain_mesh(int n) {
  TriangleMesh m;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = -kTerrainHalf + 2 * kTerrainHalf * i / (n - 1),
                   y = -kTerrainHalf + 2 * kTerrainHalf * j / (n - 1);
      const double z = 0.3 * (2 * x - 4.0 / 3 * x * x * x) * (1 - 1.125 * y * y);
      m.xyz.insert(m.xyz.end(), {float(x), float(y), float(z)});
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      m.faces.insert(m.faces.end(), {a, b, d, a, d, c});  // normals up: the outside is above
    }
  return m;
}

TEST(MeshFit, ATerrainGetsTheRidgesOfItsPolynomial) {
  const ExtractionResult exact = extract_ridges(test::polynomial_surface(
      kTerrain, Box{{-kTerrainHalf, -kTerrainHalf, -1}, {kTerrainHalf, kTerrainHalf, 1}}));
  ASSERT_GE(exact.ridges.size(), 10u);
  for (int n : {60, 100}) {
    RunRequest request;
    request.options.min_confidence = 0.5;  // the CLI's default
    const test::TurnedMeshTrial trial = test::turned_mesh_trial(terrain_mesh(n), request);
    const ExtractionResult& r = trial.plain.result;
    const double diagonal = 2 * std::sqrt(2.0) * kTerrainHalf,
                 L = trial.plain.options.feature_scale;
    // Within a feature of the rim the field holds the sheet from one side only (hidden there).
    const double inner = kTerrainHalf - L;
    ASSERT_GT(inner, 0.5 * kTerrainHalf) << "the feature scale leaves no inside to measure";
    EXPECT_TRUE(
        std::any_of(trial.plain.notices.begin(), trial.plain.notices.end(),
                    [](const auto& s) { return s.find("open sheet") != std::string::npos; }));
    const auto inside = [inner](Vec3 p) { return std::abs(p.x) < inner && std::abs(p.y) < inner; };
    const test::RidgeAgreement a = test::agreement(r, exact, 0.005 * diagonal, inside);
    std::size_t umbilics_near = 0;
    for (const Umbilic& u : exact.umbilics) {
      if (std::abs(u.k) < 1e-6) continue;  // the origin is flat: no umbilic to see in a mesh
      for (const Umbilic& m : r.umbilics)
        umbilics_near += norm(m.position - u.position) < 0.01 * diagonal;
    }
    std::printf(
        "terrain %d x %d: L %.3f, %zu ridges (exact %zu); on the truth max %.3f min %.3f, "
        "truth covered within %.2f: max %.3f min %.3f; umbilics %zu (%zu near); turned: max "
        "%.3f %.3f min %.3f %.3f\n",
        n, n, L, r.ridges.size(), exact.ridges.size(), a.share[0][0], a.share[1][0], inner,
        a.share[0][1], a.share[1][1], r.umbilics.size(), umbilics_near, trial.agreement.share[0][0],
        trial.agreement.share[0][1], trial.agreement.share[1][0], trial.agreement.share[1][1]);
    EXPECT_LE(r.ridges.size(), 2 * exact.ridges.size());
    for (int k = 0; k < 2; ++k) {
      EXPECT_GT(a.length[k][0], 0.5) << n << (k ? " min" : " max") << " ridges inside";
      EXPECT_GT(a.length[k][1], 0.5) << n << (k ? " min" : " max") << " exact ridges inside";
      EXPECT_GE(a.share[k][0], 0.95) << n << (k ? " min" : " max") << " ridges on the truth";
      EXPECT_GE(a.share[k][1], 0.95) << n << (k ? " min" : " max") << " truth covered";
      for (int d = 0; d < 2; ++d)
        EXPECT_GE(trial.agreement.share[k][d], 0.9) << n << (k ? " min" : " max") << " turned";
    }
    EXPECT_EQ(r.umbilics.size(), 4u);
    EXPECT_EQ(umbilics_near, 4u);
  }
}

}  // namespace
}  // namespace ridges
