#include "ridges/fit/mesh_measures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace ridges {

namespace {
// The umbrella's normal part is about e^2 k / 2; a flat triangle lies e^2 k / 8 from the
// surface through its vertices, a Phong triangle (surface_samples.cpp) a quarter of that at
// shape factor 3/4, when this was set. At 1/2 the second-order part cancels and what is left
// comes from the corner normals' error (a tenth of the flat sag on a coarse sphere): the term
// is now an upper bound, not re-measured.
constexpr double kFacetShare = 16;
constexpr double kWhiteNoiseGain =
    1.36;  // sqrt of the squared weights of the umbrella twice, valence 6
}  // namespace

double MeshMeasures::typical_curvature() const {
  if (!encloses) return mean_curvature;
  return std::abs(volume) > 0 ? area / (3 * std::abs(volume)) : 0.0;
}

MeshMeasures measure_mesh(const std::vector<Vec3>& vertices,
                          const std::vector<std::array<std::int32_t, 3>>& triangles) {
  MeshMeasures m;
  const std::size_t nv = vertices.size();
  std::vector<Vec3> normal(nv);
  std::vector<std::vector<std::int32_t>> ring(nv);
  std::vector<double> edges;
  edges.reserve(3 * triangles.size());
  for (const auto& t : triangles) {
    const Vec3 a = vertices[t[0]], b = vertices[t[1]], c = vertices[t[2]];
    const Vec3 n = cross(b - a, c - a);
    m.area += 0.5 * norm(n);
    m.volume += dot(a, cross(b, c)) / 6;
    for (int k = 0; k < 3; ++k) {
      normal[t[k]] = normal[t[k]] + n;
      const std::int32_t u = t[k], v = t[(k + 1) % 3];
      ring[u].push_back(v);
      ring[v].push_back(u);
      if (u < v) edges.push_back(norm(vertices[u] - vertices[v]));
    }
  }
  if (!edges.empty()) {
    std::nth_element(edges.begin(), edges.begin() + edges.size() / 2, edges.end());
    m.median_edge = edges[edges.size() / 2];
  }
  for (auto& r : ring) {
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
  }
  auto umbrella = [&](const std::vector<Vec3>& x, std::size_t v) {
    Vec3 mean;
    for (std::int32_t u : ring[v]) mean = mean + x[u];
    return ring[v].empty() ? Vec3{} : (1.0 / ring[v].size()) * mean - x[v];
  };
  // Per vertex a curvature-like height h = (umbrella . n) / (mean squared edge): smooth on a
  // smooth surface however irregular its sampling (a UV sphere's rings, a cube's corners), noisy
  // where the vertices jitter. Its own umbrella, scaled back to a length, measures the jitter.
  std::vector<double> height(nv, 0.0), edge2(nv, 0.0);
  std::vector<std::uint8_t> valid(nv, 0);
  double facet2 = 0;
  std::size_t facet_count = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    if (ring[v].empty() || !(norm(normal[v]) > 0)) continue;
    for (std::int32_t u : ring[v]) {
      const Vec3 e = vertices[u] - vertices[v];
      edge2[v] += dot(e, e);
    }
    edge2[v] /= ring[v].size();
    if (!(edge2[v] > 0)) continue;
    const double along = dot(umbrella(vertices, v), normalized(normal[v]));
    height[v] = along / edge2[v];
    valid[v] = 1;
    facet2 += along * along / (kFacetShare * kFacetShare);
    ++facet_count;
  }
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    if (!valid[v]) continue;
    double mean = 0;
    std::size_t n = 0;
    for (std::int32_t u : ring[v])
      if (valid[u]) {
        mean += height[u];
        ++n;
      }
    if (!n) continue;
    const double d = (height[v] - mean / n) * edge2[v];
    sum += d * d;
    ++count;
  }
  const double jitter = count ? std::sqrt(sum / count) / kWhiteNoiseGain : 0.0;
  // The umbrella's normal part is about -H e^2 / 2 (H the mean curvature, positive where the
  // outward normals diverge), so H = -2 height (squared here). Boundary vertices' rings are
  // one-sided (their umbrellas lean into the mesh): a vertex is inner where its triangles close a
  // fan (as many as its neighbours). The jitter adds kJitterCurvature jitter / e^2 to the
  // ring-averaged H in quadrature (a regular mesh of white noise, measured): taken off, so a noisy
  // sheet's curvature, and with it its scale, does not follow its noise.
  constexpr double kJitterCurvature = 0.44;
  std::vector<std::int32_t> fan(nv, 0);
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) ++fan[t[k]];
  const auto inner_vertex = [&](std::size_t v) {
    return valid[v] && fan[v] == static_cast<std::int32_t>(ring[v].size());
  };
  double h2 = 0, noise2 = 0;
  std::size_t inner = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    if (!inner_vertex(v)) continue;
    double mean = height[v];
    std::size_t n = 1;
    for (std::int32_t u : ring[v])
      if (inner_vertex(u)) {
        mean += height[u];
        ++n;
      }
    const double h = 2 * mean / n, jittered = kJitterCurvature * jitter / edge2[v];
    h2 += h * h;
    noise2 += jittered * jittered;
    ++inner;
  }
  m.mean_curvature = inner ? std::sqrt(std::max(0.0, h2 - noise2) / inner) : 0.0;
  m.noise = std::hypot(jitter, facet_count ? std::sqrt(facet2 / facet_count) : 0.0);
  return m;
}

}  // namespace ridges
