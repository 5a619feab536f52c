// Where a fitted field's surface is the input's (extract/input_proximity.hpp): the distance to a
// triangle against a dense sampling of it, `near` against every triangle checked, the pieces
// of a mesh kept, and a cylinder whose fit closes sheets of its own past its cap rims.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "ridges/extract/confidence.hpp"
#include "ridges/extract/input_proximity.hpp"
#include "ridges/rigid_motion.hpp"
#include "ridges/run/extraction_run.hpp"

using namespace ridges;

namespace {

using Triangles = std::vector<std::array<std::int32_t, 3>>;

Vec3 random_point(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return {u(rng), u(rng), u(rng)};
}

double sampled_distance(Vec3 p, Vec3 a, Vec3 b, Vec3 c, int n) {
  double best = INFINITY;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j)
      best = std::min(best, norm(p - (a + (double(i) / n) * (b - a) + (double(j) / n) * (c - a))));
  return best;
}

// Blender's default cylinder as a mesh: a 32-gon prism of radius 1 from y = -1 to 1, its caps
// fans around their centres.
TriangleMesh cylinder_mesh() {
  constexpr int n = 32;
  TriangleMesh m;
  for (int s : {-1, 1})
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * i / n;
      m.xyz.insert(m.xyz.end(), {float(std::cos(a)), float(s), float(std::sin(a))});
    }
  m.xyz.insert(m.xyz.end(), {0, -1, 0, 0, 1, 0});
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.faces.insert(m.faces.end(),
                   {i, n + i, j, j, n + i, n + j, 2 * n, i, j, 2 * n + 1, n + j, n + i});
  }
  return m;
}

double cylinder_distance(Vec3 p) {
  const double r = std::hypot(p.x, p.z), y = std::abs(p.y);
  if (r <= 1 && y <= 1) return std::min(1 - r, 1 - y);
  return std::hypot(std::max(r - 1, 0.0), std::max(y - 1, 0.0));
}

}  // namespace

TEST(InputProximity, TriangleDistanceIsTheNearestOfADenseSampling) {
  std::mt19937 rng(5);
  for (int t = 0; t < 200; ++t) {
    Vec3 a = random_point(rng, -1, 1), b = random_point(rng, -1, 1), c = random_point(rng, -1, 1);
    if (t % 10 == 1) c = a + 0.3 * (b - a);  // collinear
    if (t % 10 == 2) c = b;                  // a repeated vertex
    if (t % 10 == 3) b = c = a;              // a point
    const Vec3 p = random_point(rng, -2, 2);
    const double exact = std::sqrt(squared_distance_to_triangle(p, a, b, c));
    const double sampled = sampled_distance(p, a, b, c, 300);
    const double longest = std::max({norm(b - a), norm(c - b), norm(a - c)});
    // The sampling is never nearer than the triangle, and at most a lattice cell farther.
    EXPECT_LE(exact, sampled + 1e-12) << t;
    EXPECT_LE(sampled, exact + longest / 300 + 1e-12) << t;
  }
}

TEST(InputProximity, NearIsWhatCheckingEveryTriangleSays) {
  std::mt19937 rng(11);
  std::vector<Vec3> vertices;
  Triangles triangles;
  // Triangles from far smaller to far larger than the radius, and some degenerate ones.
  for (int t = 0; t < 300; ++t) {
    const double size = std::pow(10.0, -2 + 3 * (t % 7) / 6.0);
    const Vec3 o = random_point(rng, -3, 3);
    const auto first = static_cast<std::int32_t>(vertices.size());
    vertices.push_back(o);
    vertices.push_back(o + size * random_point(rng, -1, 1));
    vertices.push_back(t % 13 == 0 ? o : o + size * random_point(rng, -1, 1));
    triangles.push_back({first, first + 1, first + 2});
  }
  const double radius = 0.3;
  const InputProximity input(vertices, triangles, radius);
  int near = 0;
  for (int q = 0; q < 4000; ++q) {
    const Vec3 p = random_point(rng, -4, 4);
    double best = INFINITY;
    for (const auto& f : triangles)
      best = std::min(
          best, squared_distance_to_triangle(p, vertices[f[0]], vertices[f[1]], vertices[f[2]]));
    best = std::sqrt(best);
    if (std::abs(best - radius) < 1e-9) continue;
    EXPECT_EQ(input.near(p), best < radius) << "distance " << best;
    near += best < radius;
  }
  EXPECT_GT(near, 200);  // both answers are asked for
  EXPECT_LT(near, 3800);

  // Points just within the radius of a triangle, in every direction from its corners, edges and
  // inside: the cells must reach them. (Loose: filing at 12 times the spacing misses some of
  // these, at 6 times none; the bound is argued in input_proximity.hpp.)
  std::uniform_real_distribution<double> u(0, 1);
  int missed = 0;
  for (int q = 0; q < 20000; ++q) {
    const auto& f = triangles[q % triangles.size()];
    const Vec3 a = vertices[f[0]], b = vertices[f[1]], c = vertices[f[2]];
    double s = u(rng), t = u(rng);
    if (s + t > 1) s = 1 - s, t = 1 - t;
    if (q % 3 == 0) t = 0;      // on an edge
    if (q % 9 == 0) s = t = 0;  // at a corner
    Vec3 d = random_point(rng, -1, 1);
    const Vec3 p = a + s * (b - a) + t * (c - a) + (0.999 * radius / norm(d)) * d;
    missed += !input.near(p);
  }
  EXPECT_EQ(missed, 0);

  // A cloud: its points are the input.
  std::vector<Vec3> points;
  for (int i = 0; i < 500; ++i) points.push_back(random_point(rng, -2, 2));
  const InputProximity cloud(points, {}, radius);
  for (int q = 0; q < 2000; ++q) {
    const Vec3 p = random_point(rng, -3, 3);
    double best = INFINITY;
    for (Vec3 x : points) best = std::min(best, norm(p - x));
    if (std::abs(best - radius) > 1e-9) {
      EXPECT_EQ(cloud.near(p), best < radius);
    }
  }
}

TEST(InputProximity, KeepsOnlyTheMeshPiecesNearTheInput) {
  // Two tetrahedra's surfaces, one at the origin and one 10 away; the input is the first's.
  std::vector<Vec3> vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int v = 0; v < 4; ++v) vertices.push_back(vertices[v] + Vec3{10, 0, 0});
  std::vector<std::array<int, 3>> triangles;
  for (int base : {4, 0})  // the far one first, so that renumbering is needed
    for (std::array<int, 3> f : {std::array<int, 3>{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}})
      triangles.push_back({base + f[0], base + f[1], base + f[2]});
  const Triangles input_triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const InputProximity input({vertices.begin(), vertices.begin() + 4}, input_triangles, 0.1);
  std::vector<Vec3> kept = vertices;
  std::vector<std::array<int, 3>> kept_triangles = triangles;
  EXPECT_EQ(drop_pieces_off_input(kept, kept_triangles, input), 4);
  ASSERT_EQ(kept.size(), 4u);
  ASSERT_EQ(kept_triangles.size(), 4u);
  for (std::size_t t = 0; t < 4; ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3 was = vertices[triangles[4 + t][k]], now = kept[kept_triangles[t][k]];
      EXPECT_EQ(norm(was - now), 0);
    }
}

TEST(InputProximity, OffTheInputConfidenceIsZero) {
  ConfidenceModel model;
  model.noise = 0.01;
  model.feature_scale = 1;
  model.input = std::make_shared<InputProximity>(std::vector<Vec3>{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}},
                                                 Triangles{{0, 1, 2}}, 0.25);
  // On the triangle; above it by twice the radius; on it but within the radius of its boundary
  // (its edges: past them the fitted surface is the fit's own); just past its boundary.
  std::vector<Umbilic> umbilics(4);
  umbilics[0].position = {1, 1, 0.1};
  umbilics[1].position = {1, 1, 0.5};
  umbilics[2].position = {1, 0.2, 0};
  umbilics[3].position = {1, -0.1, 0};
  for (Umbilic& u : umbilics) u.cubic = 10;
  EXPECT_EQ(assess_umbilics(umbilics, model), 3);
  EXPECT_GT(umbilics[0].confidence, 0.99);
  EXPECT_EQ(umbilics[1].confidence, 0);
  EXPECT_EQ(umbilics[2].confidence, 0);
  EXPECT_EQ(umbilics[3].confidence, 0);
}

// A ridge of n points along `points`, with the per-point arrays assess_ridges reads.
Ridge ridge_along(std::vector<Vec3> points, bool closed) {
  Ridge r;
  r.closed = closed;
  const std::size_t n = points.size();
  r.points = std::move(points);
  r.k1.assign(n, 2.0);
  r.k2.assign(n, 1.0);
  r.P.assign(n, -1.0);
  r.residual.assign(n, 0.0);
  r.phi_slope.assign(n, 1.0);
  r.point_class.assign(n, PointClass::Crest);
  r.ends[0] = r.ends[1] = closed ? EndReason::Closed : EndReason::Limit;
  return r;
}

// Ridges that pass between the input and the band along its boundary are cut there: each piece
// keeps the points of one side, with ends "boundary" at the cuts, and its own confidence.
TEST(InputProximity, RidgesAreCutWhereTheyLeaveTheInput) {
  ConfidenceModel model;  // exact but for the input: confidence 1 on it, 0 off it
  model.input = std::make_shared<InputProximity>(
      std::vector<Vec3>{{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 0}},
      Triangles{{0, 1, 2}, {0, 2, 3}}, 0.25);
  std::vector<Ridge> ridges;
  // A closed circle half past the square's edge x = 4 (its first point repeated at the end).
  std::vector<Vec3> circle;
  constexpr int n = 200;
  for (int i = 0; i <= n; ++i) {
    const double t = 2 * std::numbers::pi * (i % n) / n + 0.1;
    circle.push_back({4 + std::cos(t), 2 + std::sin(t), 0});
  }
  ridges.push_back(ridge_along(circle, true));
  // An open ridge that dips 0.15 into the input from the band and leaves it again: a stub.
  std::vector<Vec3> dip;
  for (double x : {3.9, 3.85, 3.8, 3.74, 3.7, 3.65, 3.7, 3.74, 3.8, 3.85, 3.9})
    dip.push_back({x, 2, 0});
  ridges.push_back(ridge_along(dip, false));
  EXPECT_EQ(assess_ridges(ridges, model, 10.0), 2);
  ASSERT_EQ(ridges.size(), 5u);  // the circle in 2 pieces, the dip in 3
  std::size_t circle_points = 0;
  for (int p = 0; p < 2; ++p) {
    const Ridge& r = ridges[p];
    EXPECT_FALSE(r.closed);
    EXPECT_EQ(r.ends[0], EndReason::Boundary);
    EXPECT_EQ(r.ends[1], EndReason::Boundary);
    circle_points += r.points.size();
    const bool on = r.points[0].x < 3.75;
    for (const Vec3& q : r.points) EXPECT_EQ(q.x < 3.75, on) << q.x;  // one side each
    EXPECT_EQ(r.confidence, on ? 1.0 : 0.0);
    EXPECT_GT(r.length, 0.5);  // measured again: each piece is about half the circle
  }
  EXPECT_EQ(circle_points, std::size_t{n});  // every point once, the repeated one dropped
  // The dip: off, on (x <= 3.75: 0.18 long, under the radius), off.
  EXPECT_EQ(ridges[2].ends[0], EndReason::Limit);
  EXPECT_EQ(ridges[2].ends[1], EndReason::Boundary);
  EXPECT_EQ(ridges[3].ends[0], EndReason::Boundary);
  EXPECT_EQ(ridges[3].ends[1], EndReason::Boundary);
  EXPECT_EQ(ridges[4].ends[1], EndReason::Limit);
  EXPECT_LT(ridges[3].length, 0.25);
  EXPECT_EQ(ridges[3].confidence, 0.0);  // on the input, but a stub between two cuts
  EXPECT_EQ(ridges[2].confidence, 0.0);
}

TEST(InputProximity, AFittedCylindersOwnSheetsPastItsRimsAreNotShown) {
  // Turned and moved, so that the field's frame is not the world's; results are turned back.
  RigidMotion motion;
  const double c = std::cos(0.7), s = std::sin(0.7);
  const double R[3][3] = {{c, -s, 0}, {s * 0.6, c * 0.6, -0.8}, {s * 0.8, c * 0.8, 0.6}};
  std::copy(&R[0][0], &R[0][0] + 9, &motion.R[0][0]);
  motion.t = {3, -2, 5};
  TriangleMesh mesh = cylinder_mesh();
  for (std::size_t v = 0; v < mesh.xyz.size(); v += 3) {
    const Vec3 p = motion.apply({mesh.xyz[v], mesh.xyz[v + 1], mesh.xyz[v + 2]});
    mesh.xyz[v] = float(p.x), mesh.xyz[v + 1] = float(p.y), mesh.xyz[v + 2] = float(p.z);
  }
  const auto cylinder_distance = [&](Vec3 p) {
    return ::cylinder_distance(motion.apply_inverse(p));
  };
  RunRequest request;
  request.mesh = mesh;
  request.options.min_confidence = 0.5;  // the front ends' default
  request.surface_mesh = true;
  const RunResult shown = run_extraction(request);
  ASSERT_FALSE(shown.result.ridges.empty());
  double far = 0;
  for (const Ridge& r : shown.result.ridges)
    for (Vec3 p : r.points) far = std::max(far, cylinder_distance(p));
  for (const Umbilic& u : shown.result.umbilics) far = std::max(far, cylinder_distance(u.position));
  EXPECT_LT(far, 0.05) << "a shown ridge or umbilic off the mesh";
  ASSERT_TRUE(shown.surface);
  double surface_far = 0;
  for (Vec3 v : shown.surface->vertices) surface_far = std::max(surface_far, cylinder_distance(v));
  EXPECT_LT(surface_far, 0.05) << "a piece of the isosurface off the mesh";

  // Everything kept: the sheets are there (ridge points up to 0.39 off this fan-capped mesh),
  // at confidence 0.
  request.options.min_confidence = 0;
  request.surface_mesh = false;
  const RunResult all = run_extraction(request);
  int off = 0;
  for (const Ridge& r : all.result.ridges)
    for (std::size_t i = 0; i < r.points.size(); ++i)
      if (cylinder_distance(r.points[i]) > 0.2) {
        ++off;
        EXPECT_EQ(r.point_confidence[i], 0);
      }
  EXPECT_GT(off, 50);
  EXPECT_GT(all.result.stats.ridges_off_input, 0);
}
