#include "ridges/fit/winding_number.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "ridges/error.hpp"

namespace ridges {

namespace {

constexpr std::int32_t kLeafSize = 8;

}  // namespace

WindingNumber::WindingNumber(std::vector<Vec3> vertices,
                             const std::vector<std::array<std::int32_t, 3>>& triangles)
    : vertices_(std::move(vertices)) {
  triangles_.reserve(triangles.size());
  for (const auto& t : triangles) {
    for (std::int32_t v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= vertices_.size())
        throw Error("winding number: triangle vertex " + std::to_string(v) + " is out of range");
    triangles_.push_back(t);
  }
  if (!triangles_.empty()) {
    nodes_.reserve(2 * triangles_.size() / kLeafSize + 2);
    build(0, static_cast<std::int32_t>(triangles_.size()));
  }
}

std::int32_t WindingNumber::build(std::int32_t first, std::int32_t count) {
  const std::int32_t id = static_cast<std::int32_t>(nodes_.size());
  nodes_.emplace_back();
  Node node;
  node.lo = {INFINITY, INFINITY, INFINITY};
  node.hi = {-INFINITY, -INFINITY, -INFINITY};
  double area = 0;
  Vec3 weighted{0, 0, 0};
  for (std::int32_t t = first; t < first + count; ++t) {
    const Vec3 a = vertices_[triangles_[t][0]], b = vertices_[triangles_[t][1]],
               c = vertices_[triangles_[t][2]];
    const Vec3 n = 0.5 * cross(b - a, c - a);
    const double ta = norm(n);
    node.dipole = node.dipole + n;
    weighted = weighted + (ta / 3) * (a + b + c);
    area += ta;
    for (const Vec3& v : {a, b, c})
      for (int k = 0; k < 3; ++k) {
        node.lo[k] = std::min(node.lo[k], v[k]);
        node.hi[k] = std::max(node.hi[k], v[k]);
      }
  }
  node.centre = area > 0 ? (1 / area) * weighted : 0.5 * (node.lo + node.hi);
  // The normal is constant on a triangle, so its centroid carries its whole first moment.
  for (std::int32_t t = first; t < first + count; ++t) {
    const Vec3 a = vertices_[triangles_[t][0]], b = vertices_[triangles_[t][1]],
               c = vertices_[triangles_[t][2]];
    const Vec3 n = 0.5 * cross(b - a, c - a), x = (1.0 / 3) * (a + b + c) - node.centre;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) node.moment[i][j] += n[i] * x[j];
  }
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 q{corner & 1 ? node.hi.x : node.lo.x, corner & 2 ? node.hi.y : node.lo.y,
                 corner & 4 ? node.hi.z : node.lo.z};
    node.radius = std::max(node.radius, norm(q - node.centre));
  }
  node.first = first;
  node.count = count;
  if (count > kLeafSize) {
    // Split at the median centroid along the box's longest side.
    const Vec3 extent = node.hi - node.lo;
    const int axis =
        extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
    const auto centroid = [&](const std::array<std::int32_t, 3>& t) {
      return vertices_[t[0]][axis] + vertices_[t[1]][axis] + vertices_[t[2]][axis];
    };
    const std::int32_t half = count / 2;
    std::nth_element(triangles_.begin() + first, triangles_.begin() + first + half,
                     triangles_.begin() + first + count,
                     [&](const auto& a, const auto& b) { return centroid(a) < centroid(b); });
    node.left = build(first, half);
    node.right = build(first + half, count - half);
  }
  nodes_[id] = node;
  return id;
}

double WindingNumber::triangle_angle(std::size_t t, Vec3 p) const {
  const Vec3 a = vertices_[triangles_[t][0]] - p, b = vertices_[triangles_[t][1]] - p,
             c = vertices_[triangles_[t][2]] - p;
  const double la = norm(a), lb = norm(b), lc = norm(c);
  const double numerator = dot(a, cross(b, c));
  const double denominator = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
  return 2 * std::atan2(numerator, denominator);
}

double WindingNumber::exact(Vec3 p) const {
  double sum = 0;
  for (std::size_t t = 0; t < triangles_.size(); ++t) sum += triangle_angle(t, p);
  return sum / (4 * std::numbers::pi);
}

double WindingNumber::at(Vec3 p) const {
  if (nodes_.empty()) return 0;
  double sum = 0;
  std::int32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    const Vec3 r = node.centre - p;
    const double d = norm(r);
    if (d > kFarRatio * node.radius) {
      // sum over the cluster of a n . (x - p) / |x - p|^3 with x = centre + e, to first order
      // in e: the dipole term, and the moment M_ij times d/dr_j (r_i / |r|^3).
      const double d3 = d * d * d, d5 = d3 * d * d;
      double trace = 0, rmr = 0;
      for (int i = 0; i < 3; ++i) {
        trace += node.moment[i][i];
        for (int j = 0; j < 3; ++j) rmr += r[i] * node.moment[i][j] * r[j];
      }
      sum += dot(node.dipole, r) / d3 + trace / d3 - 3 * rmr / d5;
    } else if (node.left < 0 || top + 2 > 128) {
      for (std::int32_t t = node.first; t < node.first + node.count; ++t)
        sum += triangle_angle(static_cast<std::size_t>(t), p);
    } else {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  return sum / (4 * std::numbers::pi);
}

}  // namespace ridges
