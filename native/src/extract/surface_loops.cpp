#include "surface_loops.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace ridges {

namespace {

// Cube topology: vertex v has offsets (v & 1, v >> 1 & 1, v >> 2 & 1).
constexpr int kAxisBit[3] = {1, 2, 4};

// Root of g on [0, 1] with g(0) = g0, g(1) = g1 of opposite signs (Illinois regula falsi).
template <typename G>
double edge_root(G&& g, double g0, double g1) {
  double a = 0, b = 1, fa = g0, fb = g1;
  int side = 0;
  for (int it = 0; it < 60 && b - a > 1e-12; ++it) {
    const double c = (a * fb - b * fa) / (fb - fa);
    const double fc = g(c);
    if (fc == 0) return c;
    if ((fc < 0) == (fb < 0)) {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c;
      fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
  }
  return std::abs(fa) < std::abs(fb) ? a : b;
}

}  // namespace

void append_cell_planes(std::vector<double>& planes, double lo, double hi, int n, int first,
                        int last, int axis) {
  const double size = hi - lo;
  for (int idx = first; idx <= last; ++idx) {
    if (idx == 0 || idx == n) {
      planes.push_back(idx == 0 ? lo : lo + size);
      continue;
    }
    const double golden = 0.6180339887498949;
    const double jitter = 0.3 * (std::fmod(idx * golden + 0.37 * (axis + 1), 1.0) - 0.5);
    planes.push_back(lo + (idx + jitter) / n * size);
  }
}

SeedLattice cell_lattice(const Box& box, const Index3& subdivisions, int k0, int k1) {
  SeedLattice lattice;
  for (int a = 0; a < 3; ++a)
    append_cell_planes(lattice.planes[a], box.lo[a], box.hi[a], subdivisions[a], a == 2 ? k0 : 0,
                       a == 2 ? k1 : subdivisions[a], a);
  return lattice;
}

SurfaceLoops::SurfaceLoops(const Surface& s, SeedLattice lattice, const MakeSample& make_sample,
                           const OnLoop& on_loop)
    : s_(s), lattice_(std::move(lattice)), make_sample_(make_sample), on_loop_(on_loop) {
  for (int a = 0; a < 3; ++a) n_[a] = static_cast<int>(lattice_.planes[a].size());
  values_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2],
                 std::numeric_limits<double>::quiet_NaN());
}

long long SurfaceLoops::visit(const Index3& lo, const Index3& hi, const RunControl& control) {
  long long crossed = 0;
  for (int k = lo[2]; k < hi[2]; ++k) {
    control.check();
    for (int j = lo[1]; j < hi[1]; ++j)
      for (int i = lo[0]; i < hi[0]; ++i) crossed += sub_cell(i, j, k);
  }
  return crossed;
}

std::size_t SurfaceLoops::index(int i, int j, int k) const {
  return static_cast<std::size_t>(i) + n_[0] * (static_cast<std::size_t>(j) + n_[1] * k);
}

Vec3 SurfaceLoops::vertex(int i, int j, int k) const {
  return {lattice_.planes[0][i], lattice_.planes[1][j], lattice_.planes[2][k]};
}

double SurfaceLoops::value(int i, int j, int k) {
  double& v = values_[index(i, j, k)];
  if (std::isnan(v)) v = s_.field->value(vertex(i, j, k)) - s_.iso;
  return v;
}

// The surface sample on the lattice edge from (i, j, k) along `axis`, computed once.
int SurfaceLoops::edge_sample(int i, int j, int k, int axis) {
  const std::size_t key = index(i, j, k) * 3 + axis;
  auto it = edge_samples_.find(key);
  if (it != edge_samples_.end()) return it->second;
  const int d[3] = {axis == 0, axis == 1, axis == 2};
  const Vec3 p0 = vertex(i, j, k), p1 = vertex(i + d[0], j + d[1], k + d[2]);
  const double g0 = value(i, j, k), g1 = value(i + d[0], j + d[1], k + d[2]);
  const BSplineField& f = *s_.field;
  const double t =
      edge_root([&](double x) { return f.value(p0 + x * (p1 - p0)) - s_.iso; }, g0, g1);
  samples_.push_back(make_sample_(p0 + t * (p1 - p0)));
  const int id = static_cast<int>(samples_.size()) - 1;
  edge_samples_.emplace(key, id);
  return id;
}

// Whether the surface crosses the sub-cell (i, j, k); its loops go to on_loop.
bool SurfaceLoops::sub_cell(int i, int j, int k) {
  bool inside[8];
  int count = 0;
  for (int v = 0; v < 8; ++v) {
    inside[v] = value(i + (v & 1), j + (v >> 1 & 1), k + (v >> 2 & 1)) >= 0;
    count += inside[v];
  }
  if (count == 0 || count == 8) return false;

  // Surface samples on the sub-cell's edges; edge (v, axis) starts at vertex v with bit 0.
  auto edge_id = [&](int v, int axis) { return v * 3 + axis; };
  std::array<int, 24> sample_of;
  sample_of.fill(-1);
  for (int v = 0; v < 8; ++v)
    for (int axis = 0; axis < 3; ++axis) {
      if (v & kAxisBit[axis]) continue;
      if (inside[v] == inside[v | kAxisBit[axis]]) continue;
      sample_of[edge_id(v, axis)] =
          edge_sample(i + (v & 1), j + (v >> 1 & 1), k + (v >> 2 & 1), axis);
    }

  // Pair the samples on each face into segments: the surface's trace on the face.
  std::vector<std::array<int, 2>> segments;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int b = (axis + 1) % 3, c = (axis + 2) % 3;
      int corner[4];
      const int base = side ? kAxisBit[axis] : 0;
      corner[0] = base;
      corner[1] = base | kAxisBit[b];
      corner[2] = base | kAxisBit[b] | kAxisBit[c];
      corner[3] = base | kAxisBit[c];
      int hits[4], h = 0;
      for (int e = 0; e < 4; ++e) {
        const int v0 = corner[e], v1 = corner[(e + 1) % 4];
        const int v = std::min(v0, v1);
        const int along = (v0 ^ v1) == kAxisBit[b] ? b : c;
        const int id = sample_of[edge_id(v, along)];
        hits[e] = id;
        h += id >= 0;
      }
      if (h == 2) {
        int pair[2], q = 0;
        for (int e = 0; e < 4; ++e)
          if (hits[e] >= 0) pair[q++] = hits[e];
        segments.push_back({pair[0], pair[1]});
      } else if (h == 4) {
        // Ambiguous face: the face centre decides which corners are cut off.
        const Vec3 centre =
            0.5 * (vertex(i + (corner[0] & 1), j + (corner[0] >> 1 & 1), k + (corner[0] >> 2 & 1)) +
                   vertex(i + (corner[2] & 1), j + (corner[2] >> 1 & 1), k + (corner[2] >> 2 & 1)));
        const bool centre_inside = s_.field->value(centre) - s_.iso >= 0;
        if (inside[corner[0]] == centre_inside) {  // corners 1 and 3 are cut off
          segments.push_back({hits[0], hits[1]});
          segments.push_back({hits[2], hits[3]});
        } else {  // corners 0 and 2 are cut off
          segments.push_back({hits[3], hits[0]});
          segments.push_back({hits[1], hits[2]});
        }
      }
    }

  // Chain the segments into loops (every sample lies on two faces).
  std::vector<bool> used(segments.size(), false);
  for (std::size_t first = 0; first < segments.size(); ++first) {
    if (used[first]) continue;
    std::vector<int> loop{segments[first][0]};
    int current = segments[first][1];
    used[first] = true;
    bool closed = false;
    for (std::size_t guard = 0; guard <= segments.size(); ++guard) {
      if (current == loop.front()) {
        closed = true;
        break;
      }
      loop.push_back(current);
      bool advanced = false;
      for (std::size_t s = 0; s < segments.size(); ++s) {
        if (used[s]) continue;
        if (segments[s][0] == current || segments[s][1] == current) {
          current = segments[s][0] == current ? segments[s][1] : segments[s][0];
          used[s] = true;
          advanced = true;
          break;
        }
      }
      if (!advanced) break;
    }
    if (closed && loop.size() >= 3)
      on_loop_(samples_, loop, norm(vertex(i + 1, j + 1, k + 1) - vertex(i, j, k)));
  }
  return true;
}

}  // namespace ridges
