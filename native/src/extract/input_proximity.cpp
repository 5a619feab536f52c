#include "ridges/extract/input_proximity.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace ridges {

namespace {

double squared_distance_to_segment(Vec3 p, Vec3 a, Vec3 b) {
  const Vec3 ab = b - a;
  const double length2 = dot(ab, ab);
  const double t = length2 > 0 ? std::clamp(dot(p - a, ab) / length2, 0.0, 1.0) : 0.0;
  const Vec3 d = p - (a + t * ab);
  return dot(d, d);
}

std::array<std::int64_t, 3> cell_of(Vec3 p, double cell) {
  return {static_cast<std::int64_t>(std::floor(p.x / cell)),
          static_cast<std::int64_t>(std::floor(p.y / cell)),
          static_cast<std::int64_t>(std::floor(p.z / cell))};
}

}  // namespace

double squared_distance_to_triangle(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 n = cross(b - a, c - a);
  const double n2 = dot(n, n);
  // Inside the triangle's prism the distance is to its plane; elsewhere to its nearest edge.
  if (n2 > 0 && dot(cross(b - a, p - a), n) >= 0 && dot(cross(c - b, p - b), n) >= 0 &&
      dot(cross(a - c, p - c), n) >= 0) {
    const double h = dot(p - a, n);
    return h * h / n2;
  }
  return std::min({squared_distance_to_segment(p, a, b), squared_distance_to_segment(p, b, c),
                   squared_distance_to_segment(p, c, a)});
}

InputProximity::InputProximity(std::vector<Vec3> vertices,
                               const std::vector<std::array<std::int32_t, 3>>& triangles,
                               double radius)
    : vertices_(std::move(vertices)), triangles_(triangles), points_(radius), radius_(radius) {
  if (triangles_.empty()) {
    cell_ = radius;
    for (std::size_t i = 0; i < vertices_.size(); ++i)
      points_.add(vertices_[i], static_cast<int>(i));
    return;
  }
  // Cells at least radius (1 + 1 / (2 sqrt 3)) wide, wider where the surface would need more
  // than kMaxInputCells of them (a large plane against a small --scale); the spacing keeps every
  // point of a triangle within cell - radius = spacing / sqrt 3 of a filed point.
  double area = 0;
  for (const std::array<std::int32_t, 3>& f : triangles_)
    area += 0.5 * norm(cross(vertices_[f[1]] - vertices_[f[0]], vertices_[f[2]] - vertices_[f[0]]));
  cell_ = std::max(radius * (1 + 0.5 / std::sqrt(3.0)), std::sqrt(area / kMaxInputCells));
  const double spacing = std::sqrt(3.0) * (cell_ - radius);
  // Each triangle is split at the midpoint of its longest edge until no edge is longer than the
  // spacing (a sliver gives pieces along its length, not a square lattice), and filed under its
  // pieces' corners' cells.
  struct Piece {
    Vec3 a, b, c;
  };
  const auto file_in = [this](std::unordered_map<std::int64_t, std::vector<std::int32_t>>& cells,
                              std::int32_t id, Vec3 p) {
    const auto [i, j, k] = cell_of(p, cell_);
    std::vector<std::int32_t>& cell = cells[spatial_hash_key(i, j, k)];
    if (cell.empty() || cell.back() != id) cell.push_back(id);  // each one once a cell
  };
  std::vector<Piece> stack;
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    const auto id = static_cast<std::int32_t>(t);
    auto file = [&](Vec3 p) { file_in(cells_, id, p); };
    stack.assign(
        1, {vertices_[triangles_[t][0]], vertices_[triangles_[t][1]], vertices_[triangles_[t][2]]});
    file(stack[0].a);
    file(stack[0].b);
    file(stack[0].c);
    while (!stack.empty()) {
      Piece q = stack.back();
      stack.pop_back();
      const double ab = dot(q.b - q.a, q.b - q.a), bc = dot(q.c - q.b, q.c - q.b),
                   ca = dot(q.a - q.c, q.a - q.c);
      if (!(std::max({ab, bc, ca}) > spacing * spacing)) continue;  // NaN-safe: no split
      // Rotate so that a-b is the longest edge, then split it.
      if (bc >= ab && bc >= ca)
        q = {q.b, q.c, q.a};
      else if (ca >= ab && ca >= bc)
        q = {q.c, q.a, q.b};
      const Vec3 m = 0.5 * (q.a + q.b);
      file(m);
      stack.push_back({q.a, m, q.c});
      stack.push_back({m, q.b, q.c});
    }
  }
  // The boundary: edges of one triangle, cut into pieces a spacing long, filed the same way.
  std::map<std::pair<std::int32_t, std::int32_t>, int> uses;
  for (const std::array<std::int32_t, 3>& f : triangles_)
    for (int k = 0; k < 3; ++k) ++uses[std::minmax(f[k], f[(k + 1) % 3])];
  for (const auto& [e, count] : uses) {
    if (count != 1) continue;
    const auto id = static_cast<std::int32_t>(edges_.size());
    edges_.push_back({e.first, e.second});
    const Vec3 a = vertices_[e.first], b = vertices_[e.second];
    const double pieces = std::ceil(norm(b - a) / spacing);
    const int n = pieces >= 1 && pieces < 1e6 ? static_cast<int>(pieces) : 1;
    for (int i = 0; i <= n; ++i) file_in(edge_cells_, id, a + (double(i) / n) * (b - a));
  }
}

bool InputProximity::near(Vec3 p) const {
  if (triangles_.empty()) {
    bool found = false;
    points_.for_each_within(p, radius_, [&](int, Vec3) { found = true; });
    return found;
  }
  const double r2 = radius_ * radius_;
  auto near_in = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    const auto it = cells_.find(spatial_hash_key(i, j, k));
    if (it == cells_.end()) return false;
    for (std::int32_t t : it->second) {
      const std::array<std::int32_t, 3>& f = triangles_[t];
      if (squared_distance_to_triangle(p, vertices_[f[0]], vertices_[f[1]], vertices_[f[2]]) < r2)
        return true;
    }
    return false;
  };
  const auto [ci, cj, ck] = cell_of(p, cell_);
  // p's own cell first: a point on the surface nearly always finds its triangle there.
  if (near_in(ci, cj, ck)) return true;
  for (std::int64_t i = ci - 1; i <= ci + 1; ++i)
    for (std::int64_t j = cj - 1; j <= cj + 1; ++j)
      for (std::int64_t k = ck - 1; k <= ck + 1; ++k)
        if ((i != ci || j != cj || k != ck) && near_in(i, j, k)) return true;
  return false;
}

bool InputProximity::near_boundary(Vec3 p) const {
  if (edges_.empty()) return false;
  const double r2 = radius_ * radius_;
  const auto [ci, cj, ck] = cell_of(p, cell_);
  for (std::int64_t i = ci - 1; i <= ci + 1; ++i)
    for (std::int64_t j = cj - 1; j <= cj + 1; ++j)
      for (std::int64_t k = ck - 1; k <= ck + 1; ++k) {
        const auto it = edge_cells_.find(spatial_hash_key(i, j, k));
        if (it == edge_cells_.end()) continue;
        for (std::int32_t e : it->second)
          if (squared_distance_to_segment(p, vertices_[edges_[e][0]], vertices_[edges_[e][1]]) < r2)
            return true;
      }
  return false;
}

long long drop_pieces_off_input(std::vector<Vec3>& vertices,
                                std::vector<std::array<int, 3>>& triangles,
                                const InputProximity& input) {
  // Union-find over the vertices, joined by the triangles' edges.
  std::vector<int> parent(vertices.size());
  for (std::size_t v = 0; v < parent.size(); ++v) parent[v] = static_cast<int>(v);
  auto root = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const std::array<int, 3>& t : triangles)
    for (int k = 1; k < 3; ++k) parent[root(t[k])] = root(t[0]);
  std::vector<char> near(vertices.size(), 0);
  for (std::size_t v = 0; v < vertices.size(); ++v)
    if (!near[root(static_cast<int>(v))] && input.near(vertices[v]))
      near[root(static_cast<int>(v))] = 1;
  const std::size_t before = triangles.size();
  std::erase_if(triangles, [&](const std::array<int, 3>& t) { return !near[root(t[0])]; });
  // Renumber the vertices the kept triangles use.
  std::vector<int> index(vertices.size(), -1);
  std::vector<Vec3> kept;
  for (std::array<int, 3>& t : triangles)
    for (int& v : t) {
      if (index[v] < 0) {
        index[v] = static_cast<int>(kept.size());
        kept.push_back(vertices[v]);
      }
      v = index[v];
    }
  vertices = std::move(kept);
  return static_cast<long long>(before - triangles.size());
}

}  // namespace ridges
