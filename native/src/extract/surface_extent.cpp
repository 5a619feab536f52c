#include "ridges/extract/surface_extent.hpp"

#include <algorithm>
#include <utility>

namespace ridges {

namespace {

// The union of box_of(item) over a non-empty list.
template <typename Items, typename BoxOf>
Box union_of(const Items& items, const BoxOf& box_of) {
  Box u = box_of(items.front());
  for (const auto& item : items) {
    const Box b = box_of(item);
    for (int a = 0; a < 3; ++a) {
      u.lo[a] = std::min(u.lo[a], b.lo[a]);
      u.hi[a] = std::max(u.hi[a], b.hi[a]);
    }
  }
  return u;
}

// The two halves of a tensor-product Bezier cell split at the middle of `axis` (de Casteljau at
// t = 1/2 on every line of coefficients along that axis; x varies fastest).
std::pair<BezierCell, BezierCell> halve(const BezierCell& c, int axis) {
  const Index3 n{c.degree[0] + 1, c.degree[1] + 1, c.degree[2] + 1};
  const int len = n[axis];
  const std::size_t stride = axis == 0 ? 1 : (axis == 1 ? n[0] : n[0] * n[1]);
  std::pair<BezierCell, BezierCell> out{c, c};
  const double mid = 0.5 * (c.box.lo[axis] + c.box.hi[axis]);
  out.first.box.hi[axis] = mid;
  out.second.box.lo[axis] = mid;
  std::vector<double> line(len);
  for (std::size_t idx = 0; idx < c.coefficients.size(); ++idx) {
    if ((idx / stride) % len != 0) continue;  // one pass per line, from its first coefficient
    for (int i = 0; i < len; ++i) line[i] = c.coefficients[idx + i * stride];
    for (int r = 1; r < len; ++r) {
      out.first.coefficients[idx + (r - 1) * stride] = line[0];
      for (int i = 0; i + r < len; ++i) line[i] = 0.5 * (line[i] + line[i + 1]);
      out.second.coefficients[idx + (len - r) * stride] = line[len - r];
    }
    out.first.coefficients[idx + (len - 1) * stride] = line[0];
    out.second.coefficients[idx] = line[0];
  }
  for (BezierCell* h : {&out.first, &out.second}) {
    const auto [lo, hi] = std::minmax_element(h->coefficients.begin(), h->coefficients.end());
    h->min = *lo;
    h->max = *hi;
  }
  return out;
}

}  // namespace

Box surface_extent(const Surface& s, const SurfaceCells& cells,
                   const SurfaceExtentOptions& options) {
  const BSplineField& f = *s.field;
  if (cells.retained.empty()) return f.domain();
  if (static_cast<long long>(cells.retained.size()) * 8 > options.max_boxes)
    return union_of(cells.retained, [&](const Index3& c) { return f.cell_box(c); });
  std::vector<BezierCell> live;
  for (const Index3& c : cells.retained) live.push_back(f.bezier_cell(c));
  const auto box_of = [](const BezierCell& c) { return c.box; };
  for (int level = 0; level < options.max_levels; ++level) {
    // Finer levels shrink the union by less than one box per side: once even that cannot bring
    // its diagonal below the domain's / kExtentSizeFactor, the extent does not matter.
    const Box now = union_of(live, box_of);
    Vec3 widest{0, 0, 0};
    for (const BezierCell& c : live)
      for (int a = 0; a < 3; ++a) widest[a] = std::max(widest[a], c.box.size()[a]);
    Vec3 least = now.size() - 2.0 * widest;
    for (int a = 0; a < 3; ++a) least[a] = std::max(0.0, least[a]);
    if (norm(least) >= f.domain().diagonal() / kExtentSizeFactor) return now;
    std::vector<BezierCell> finer;
    for (const BezierCell& c : live) {
      std::vector<BezierCell> parts{c};
      for (int a = 0; a < 3; ++a) {
        std::vector<BezierCell> split;
        for (const BezierCell& p : parts) {
          auto [lo, hi] = halve(p, a);
          split.push_back(std::move(lo));
          split.push_back(std::move(hi));
        }
        parts.swap(split);
      }
      for (BezierCell& p : parts)
        if (p.min <= s.iso && s.iso <= p.max) finer.push_back(std::move(p));
    }
    if (finer.empty() || static_cast<int>(finer.size()) > options.max_boxes) break;
    live.swap(finer);
  }
  return union_of(live, box_of);
}

double automatic_size(const Box& domain, const Box& extent) {
  return std::min(domain.diagonal(), kExtentSizeFactor * extent.diagonal());
}

}  // namespace ridges
