#include "ridges/extract/surface_cells.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

namespace ridges {

namespace {

// Which coefficient blocks (the block at c holds c .. c + degree per axis) of a dense array may
// straddle iso: running minima and maxima along x and y per z layer, kept per layer as two bits
// (the minimum at or below iso, the maximum at or above), then or-ed along z per cell layer. The
// bounds are rounded outward to floats first, so they only ever widen: a cell they keep is
// confirmed by its Bezier range as before. One pass over the array instead of a gather of
// (degree+1)^3 per cell (with the Bezier matrices computed once per cell, the CT head's
// 6.5M-cell stage went from 7.2 to 1.3 s), and one byte per coefficient (the two floats of
// each block's bounds were as large as the coefficients themselves at 512^3).
class DenseBlockStraddles {
 public:
  DenseBlockStraddles(const std::vector<double>& v, Index3 n, Index3 deg, double iso,
                      const RunControl& control)
      : blocks_{n[0] - deg[0], n[1] - deg[1], n[2] - deg[2]}, deg_(deg) {
    // Indexed by a block's first coefficient (cell_span - degree), so repeated knots work too.
    const std::size_t layer = static_cast<std::size_t>(blocks_[0]) * blocks_[1];
    sides_.resize(layer * n[2]);
    tbb::parallel_for(0, n[2], [&](int z) {
      control.check();
      std::vector<double> row_lo(static_cast<std::size_t>(blocks_[0]) * n[1]),
          row_hi(row_lo.size());
      for (int y = 0; y < n[1]; ++y) {
        const double* row = v.data() + static_cast<std::size_t>(n[0]) * (y + std::size_t(n[1]) * z);
        for (int x = 0; x < blocks_[0]; ++x) {
          double a = row[x], b = row[x];
          for (int d = 1; d <= deg[0]; ++d) {
            a = std::min(a, row[x + d]);
            b = std::max(b, row[x + d]);
          }
          row_lo[x + std::size_t(blocks_[0]) * y] = a;
          row_hi[x + std::size_t(blocks_[0]) * y] = b;
        }
      }
      std::uint8_t* out = sides_.data() + layer * z;
      for (int y = 0; y < blocks_[1]; ++y)
        for (int x = 0; x < blocks_[0]; ++x) {
          double a = row_lo[x + std::size_t(blocks_[0]) * y],
                 b = row_hi[x + std::size_t(blocks_[0]) * y];
          for (int d = 1; d <= deg[1]; ++d) {
            a = std::min(a, row_lo[x + std::size_t(blocks_[0]) * (y + d)]);
            b = std::max(b, row_hi[x + std::size_t(blocks_[0]) * (y + d)]);
          }
          out[x + std::size_t(blocks_[0]) * y] = static_cast<std::uint8_t>(
              (down(a) <= iso ? kBelow : 0) | (up(b) >= iso ? kAbove : 0));
        }
    });
  }

  // Whether the block starting at coefficient (x, y, z) may straddle iso.
  bool may_straddle(int x, int y, int z) const {
    const std::size_t layer = static_cast<std::size_t>(blocks_[0]) * blocks_[1];
    const std::size_t at = x + static_cast<std::size_t>(blocks_[0]) * y;
    std::uint8_t sides = 0;
    for (int d = 0; d <= deg_[2]; ++d) sides |= sides_[at + layer * (z + d)];
    return sides == (kBelow | kAbove);
  }

 private:
  static constexpr std::uint8_t kBelow = 1, kAbove = 2;
  static float down(double v) {
    const float f = static_cast<float>(v);
    return f <= v ? f : std::nextafter(f, -std::numeric_limits<float>::infinity());
  }
  static float up(double v) {
    const float f = static_cast<float>(v);
    return f >= v ? f : std::nextafter(f, std::numeric_limits<float>::infinity());
  }

  Index3 blocks_, deg_;
  std::vector<std::uint8_t> sides_;  // per z layer: kBelow, kAbove of its x-y block bounds
};

// A constant field straddles its own value everywhere: every cell would be kept and every
// "ridge" would be rounding noise.
void check_not_constant(const SurfaceCells& out) {
  if (out.field_min == out.field_max) {
    std::ostringstream msg;
    msg << "the field is constant (every value is " << out.field_min << "): it has no surface";
    throw Error(msg.str());
  }
}

SurfaceCells finish(SurfaceCells out, std::vector<std::vector<Index3>>& layers, const Surface& s) {
  for (auto& layer : layers) out.retained.insert(out.retained.end(), layer.begin(), layer.end());
  if (out.retained.empty()) {
    std::ostringstream msg;
    msg << "no surface at this isovalue: " << s.iso << " is outside the range of the field ["
        << out.field_min << ", " << out.field_max << "]";
    if (s.iso >= out.field_min && s.iso <= out.field_max)
      msg.str("no surface at this isovalue: no cell of the field straddles it");
    throw Error(msg.str());
  }
  return out;
}

SurfaceCells dense_surface_cells(const Surface& s, const std::vector<double>& values,
                                 const RunControl& control) {
  const BSplineField& f = *s.field;
  const Index3 n = f.num_cells(), deg = f.degree();
  SurfaceCells out;
  out.total = out.examined = static_cast<long long>(n[0]) * n[1] * n[2];
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  out.field_min = *lo;
  out.field_max = *hi;
  check_not_constant(out);
  const DenseBlockStraddles bounds(values, f.coefficients().size(), deg, s.iso, control);
  std::array<std::vector<int>, 3> first;
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < n[a]; ++c) first[a].push_back(f.knots(a).cell_span(c) - deg[a]);
  std::vector<std::vector<Index3>> layers(n[2]);
  tbb::parallel_for(0, n[2], [&](int z) {
    control.check();
    for (int y = 0; y < n[1]; ++y)
      for (int x = 0; x < n[0]; ++x) {
        if (!bounds.may_straddle(first[0][x], first[1][y], first[2][z])) continue;
        const auto [bmin, bmax] = f.bezier_range({x, y, z});
        if (bmin <= s.iso && s.iso <= bmax) layers[z].push_back({x, y, z});
      }
  });
  return finish(std::move(out), layers, s);
}

}  // namespace

SurfaceCells find_surface_cells(const Surface& s, const RunControl& control) {
  const BSplineField& f = *s.field;
  const Index3 n = f.num_cells();
  const Index3 deg = f.degree();
  SurfaceCells out;
  out.total = static_cast<long long>(n[0]) * n[1] * n[2];

  // A cell can hold the surface only if its coefficient block (the B-spline coefficients of a
  // cell also bound it, and cost no extraction) straddles iso; confirmed with the tighter Bezier
  // range. Sparse stores name the cells worth looking at; dense ones are scanned layer by layer.
  if (const std::vector<double>* values = f.coefficients().dense_values())
    return dense_surface_cells(s, *values, control);
  const std::optional<std::vector<Index3>> candidates = f.coefficients().candidate_cells(deg);
  const int layers_count = candidates ? 64 : n[2];
  std::vector<std::vector<Index3>> layers(layers_count);
  std::vector<double> layer_min(layers_count, std::numeric_limits<double>::infinity());
  std::vector<double> layer_max(layers_count, -std::numeric_limits<double>::infinity());
  auto visit = [&](const Index3& cell, int layer, std::vector<double>& block) {
    Index3 first;
    for (int a = 0; a < 3; ++a) first[a] = f.knots(a).cell_span(cell[a]) - deg[a];
    f.coefficients().gather(first, {deg[0] + 1, deg[1] + 1, deg[2] + 1}, block.data());
    const auto [lo, hi] = std::minmax_element(block.begin(), block.end());
    layer_min[layer] = std::min(layer_min[layer], *lo);
    layer_max[layer] = std::max(layer_max[layer], *hi);
    if (!(*lo <= s.iso && s.iso <= *hi)) return;
    const auto [bmin, bmax] = f.bezier_range(cell);
    if (bmin <= s.iso && s.iso <= bmax) layers[layer].push_back(cell);
  };
  const std::size_t block_size = static_cast<std::size_t>(deg[0] + 1) * (deg[1] + 1) * (deg[2] + 1);
  if (candidates) {
    out.examined = static_cast<long long>(candidates->size());
    const std::size_t chunk = (candidates->size() + layers_count - 1) / layers_count;
    tbb::parallel_for(0, layers_count, [&](int layer) {
      control.check();
      std::vector<double> block(block_size);
      const std::size_t begin = layer * chunk, end = std::min(candidates->size(), begin + chunk);
      for (std::size_t i = begin; i < end; ++i) {
        if (i % 1024 == 0) control.check();
        const Index3& c = (*candidates)[i];
        if (c[0] < 0 || c[1] < 0 || c[2] < 0 || c[0] >= n[0] || c[1] >= n[1] || c[2] >= n[2])
          continue;
        visit(c, layer, block);
      }
    });
  } else {
    out.examined = out.total;
    tbb::parallel_for(0, n[2], [&](int z) {
      control.check();
      std::vector<double> block(block_size);
      for (int y = 0; y < n[1]; ++y)
        for (int x = 0; x < n[0]; ++x) visit({x, y, z}, z, block);
    });
  }
  out.field_min = *std::min_element(layer_min.begin(), layer_min.end());
  out.field_max = *std::max_element(layer_max.begin(), layer_max.end());
  check_not_constant(out);
  return finish(std::move(out), layers, s);
}

}  // namespace ridges
