#include "ridges/fit/surface_samples.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <unordered_map>

#include "ridges/error.hpp"

namespace ridges {

namespace {
constexpr double kMaxSamples = 4e7;  // about 2.6 GB of samples and their basis functions

// Phong tessellation (Boubekeur & Alexa 2008): the flat point blended with its projections on
// the corners' tangent planes. A meshed sphere's triangles bulge onto the sphere (their flat
// interiors would be sampling noise of e^2 k / 8); faces of a crease keep their normal and stay
// flat. Shape factor 1/2, not their 3/4: the projections lift the flat point by twice its sag,
// so 1/2 puts it on the surface through the vertices to second order, where 3/4 overshoots by
// half the sag (every facet of a coarse mesh then curved 1.5 times, creased at its vertices: a
// subdivided cube got two crests beside each edge and confidence that ranked them above it).
Vec3 phong(Vec3 flat, const std::array<double, 3>& b, const std::array<Vec3, 3>& v,
           const Vec3 (&n)[3]) {
  constexpr double kShape = 0.5;  // SurfaceSamples.PhongPointsLieOnACoarselyMeshedSphere
  Vec3 projected;
  for (int k = 0; k < 3; ++k) projected = projected + b[k] * (flat - dot(flat - v[k], n[k]) * n[k]);
  return (1 - kShape) * flat + kShape * projected;
}

// A lattice point on a triangle's edge, named by the edge (its vertices in ascending order) and
// its place along it from the first vertex, the fraction index / size in lowest terms. The
// triangle on the other side computes the same point where its lattice has that fraction too
// (lattices of 2 and 4 share the midpoint: i / m is correctly rounded, so equal fractions give
// equal barycentric weights).
struct EdgePoint {
  std::int32_t lo, hi;
  int size, index;
  bool operator==(const EdgePoint&) const = default;
};
struct EdgePointHash {
  std::size_t operator()(const EdgePoint& e) const {
    std::size_t h = static_cast<std::uint32_t>(e.lo);
    h = h * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint32_t>(e.hi);
    h = h * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint32_t>(e.size << 16 | e.index);
    return h ^ (h >> 29);
  }
};

double corner_angle(Vec3 a, Vec3 b, Vec3 c) {  // at a
  const Vec3 u = b - a, v = c - a;
  return std::atan2(norm(cross(u, v)), dot(u, v));
}
}  // namespace

std::vector<FitSample> sample_mesh(const std::vector<Vec3>& vertices,
                                   const std::vector<std::array<std::int32_t, 3>>& triangles,
                                   const MeshSamplingOptions& options) {
  const std::size_t nv = vertices.size(), nf = triangles.size();
  std::vector<Vec3> face_normal(nf);
  std::vector<double> area(nf);
  std::vector<int> lattice(nf, 0);
  double total = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& t = triangles[f];
    const Vec3 a = vertices[t[0]], b = vertices[t[1]], c = vertices[t[2]];
    const Vec3 n = cross(b - a, c - a);
    area[f] = 0.5 * norm(n);
    if (!(area[f] > 0)) continue;
    face_normal[f] = normalized(n);
    const double longest = std::max({norm(b - a), norm(c - b), norm(a - c)});
    lattice[f] = std::max(1, static_cast<int>(std::ceil(longest / options.spacing)));
    total += 0.5 * (lattice[f] + 1.0) * (lattice[f] + 2.0);
  }
  if (total > kMaxSamples)
    throw Error("the mesh would need " + std::to_string(static_cast<long long>(total)) +
                " surface samples at spacing " + std::to_string(options.spacing) +
                ": use a larger --scale");

  // Faces around each vertex (compressed rows).
  std::vector<std::size_t> start(nv + 1, 0), around;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) ++start[t[k] + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  around.resize(start[nv]);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) around[fill[triangles[f][k]]++] = f;
  }
  // Corner normal: angle-weighted normals of the faces at the vertex within the crease angle.
  const double crease = std::cos(options.crease_degrees * std::numbers::pi / 180);
  auto corner_normal = [&](std::size_t f, int k) {
    const std::int32_t v = triangles[f][k];
    Vec3 sum;
    for (std::size_t i = start[v]; i < start[v + 1]; ++i) {
      const std::size_t g = around[i];
      if (!(area[g] > 0) || dot(face_normal[g], face_normal[f]) < crease) continue;
      const auto& t = triangles[g];
      const int at = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
      const double angle =
          corner_angle(vertices[t[at]], vertices[t[(at + 1) % 3]], vertices[t[(at + 2) % 3]]);
      sum = sum + angle * face_normal[g];
    }
    return norm(sum) > 0 ? normalized(sum) : face_normal[f];
  };

  // Lattice points inside a triangle are its own. Vertices are shared, so they are gathered
  // once with the weight of all their triangles' shares (a fine mesh, whose triangles are
  // smaller than the spacing, is sampled at its vertices only); so are the points on an edge
  // that both its triangles' lattices have and agree on (not across a crease, where each
  // side's corner normals bend its own Phong edge). The same energy with a third fewer samples
  // on the camel: every sample costs the fit a third-order jet per iteration.
  std::vector<FitSample> samples;
  samples.reserve(static_cast<std::size_t>(total / 3) + nv);
  std::unordered_map<EdgePoint, std::size_t, EdgePointHash> on_edge;
  const double same_place = 1e-9 * options.spacing;
  auto edge_point = [&](std::int32_t a, std::int32_t b, int m, int from_a) {
    const int g = std::gcd(m, from_a);
    return a < b ? EdgePoint{a, b, m / g, from_a / g} : EdgePoint{b, a, m / g, (m - from_a) / g};
  };
  std::vector<double> vertex_weight(nv, 0.0);
  std::vector<Vec3> vertex_normal(nv);
  for (std::size_t f = 0; f < nf; ++f) {
    if (!lattice[f]) continue;
    const auto& t = triangles[f];
    const Vec3 corner[3] = {corner_normal(f, 0), corner_normal(f, 1), corner_normal(f, 2)};
    const int m = lattice[f];
    const double weight = area[f] / (0.5 * (m + 1.0) * (m + 2.0));
    for (int k = 0; k < 3; ++k) {
      vertex_weight[t[k]] += weight;
      vertex_normal[t[k]] = vertex_normal[t[k]] + weight * corner[k];
    }
    for (int i = 0; i <= m; ++i)
      for (int j = 0; i + j <= m; ++j) {
        if ((i == 0 && j == 0) || i == m || j == m) continue;  // a vertex
        const double u = static_cast<double>(i) / m, v = static_cast<double>(j) / m, w = 1 - u - v;
        const Vec3 flat = w * vertices[t[0]] + u * vertices[t[1]] + v * vertices[t[2]];
        const Vec3 p =
            phong(flat, {w, u, v}, {vertices[t[0]], vertices[t[1]], vertices[t[2]]}, corner);
        const Vec3 n = w * corner[0] + u * corner[1] + v * corner[2];
        const FitSample sample{p, norm(n) > 0 ? normalized(n) : face_normal[f], weight};
        if (i > 0 && j > 0 && i + j < m) {
          samples.push_back(sample);
          continue;
        }
        const EdgePoint key = j == 0   ? edge_point(t[0], t[1], m, i)
                              : i == 0 ? edge_point(t[0], t[2], m, j)
                                       : edge_point(t[1], t[2], m, j);
        const auto [it, fresh] = on_edge.try_emplace(key, samples.size());
        if (!fresh) {
          FitSample& twin = samples[it->second];
          if (norm(twin.position - sample.position) <= same_place &&
              dot(twin.normal, sample.normal) >= 1 - 1e-12) {
            twin.weight += weight;
            continue;
          }
        }
        samples.push_back(sample);
      }
  }
  for (std::size_t v = 0; v < nv; ++v)
    if (vertex_weight[v] > 0 && norm(vertex_normal[v]) > 0)
      samples.push_back({vertices[v], normalized(vertex_normal[v]), vertex_weight[v]});
  return samples;
}

}  // namespace ridges
