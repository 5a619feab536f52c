#include "ridges/extract/surface_cells.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

namespace ridges {

namespace {

// Bounds of every coefficient block (the block at c holds c .. c + degree per axis) from a dense
// array: running minima and maxima along x and y per z layer, then along z per cell layer. The
// floats are rounded outward, so the bounds only ever widen: a cell they keep is confirmed by
// its Bezier range as before. One pass over the array instead of a gather of (degree+1)^3 per
// cell (with the Bezier matrices computed once per cell, the CT head's 6.5M-cell stage went
// from 7.2 to 1.3 s).
class DenseBlockBounds {
 public:
  DenseBlockBounds(const std::vector<double>& v, Index3 n, Index3 deg, const RunControl& control)
      : blocks_{n[0] - deg[0], n[1] - deg[1], n[2] - deg[2]}, deg_(deg) {
    // Indexed by a block's first coefficient (cell_span - degree), so repeated knots work too.
    const std::size_t layer = static_cast<std::size_t>(blocks_[0]) * blocks_[1];
    lo_.resize(layer * n[2]);
    hi_.resize(layer * n[2]);
    tbb::parallel_for(0, n[2], [&](int z) {
      control.check();
      std::vector<float> row_lo(static_cast<std::size_t>(blocks_[0]) * n[1]), row_hi(row_lo.size());
      for (int y = 0; y < n[1]; ++y) {
        const double* row = v.data() + static_cast<std::size_t>(n[0]) * (y + std::size_t(n[1]) * z);
        for (int x = 0; x < blocks_[0]; ++x) {
          double a = row[x], b = row[x];
          for (int d = 1; d <= deg[0]; ++d) {
            a = std::min(a, row[x + d]);
            b = std::max(b, row[x + d]);
          }
          row_lo[x + std::size_t(blocks_[0]) * y] = down(a);
          row_hi[x + std::size_t(blocks_[0]) * y] = up(b);
        }
      }
      float* out_lo = lo_.data() + layer * z;
      float* out_hi = hi_.data() + layer * z;
      for (int y = 0; y < blocks_[1]; ++y)
        for (int x = 0; x < blocks_[0]; ++x) {
          float a = row_lo[x + std::size_t(blocks_[0]) * y],
                b = row_hi[x + std::size_t(blocks_[0]) * y];
          for (int d = 1; d <= deg[1]; ++d) {
            a = std::min(a, row_lo[x + std::size_t(blocks_[0]) * (y + d)]);
            b = std::max(b, row_hi[x + std::size_t(blocks_[0]) * (y + d)]);
          }
          out_lo[x + std::size_t(blocks_[0]) * y] = a;
          out_hi[x + std::size_t(blocks_[0]) * y] = b;
        }
    });
  }

  // Whether the block starting at coefficient (x, y, z) may straddle iso.
  bool may_straddle(int x, int y, int z, double iso) const {
    const std::size_t layer = static_cast<std::size_t>(blocks_[0]) * blocks_[1];
    const std::size_t at = x + static_cast<std::size_t>(blocks_[0]) * y;
    float a = lo_[at + layer * z], b = hi_[at + layer * z];
    for (int d = 1; d <= deg_[2]; ++d) {
      a = std::min(a, lo_[at + layer * (z + d)]);
      b = std::max(b, hi_[at + layer * (z + d)]);
    }
    return a <= iso && iso <= b;
  }

 private:
  static float down(double v) {
    const float f = static_cast<float>(v);
    return f <= v ? f : std::nextafter(f, -std::numeric_limits<float>::infinity());
  }
  static float up(double v) {
    const float f = static_cast<float>(v);
    return f >= v ? f : std::nextafter(f, std::numeric_limits<float>::infinity());
  }

  Index3 blocks_, deg_;
  std::vector<float> lo_, hi_;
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
  const DenseBlockBounds bounds(values, f.coefficients().size(), deg, control);
  std::array<std::vector<int>, 3> first;
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < n[a]; ++c) first[a].push_back(f.knots(a).cell_span(c) - deg[a]);
  std::vector<std::vector<Index3>> layers(n[2]);
  tbb::parallel_for(0, n[2], [&](int z) {
    control.check();
    for (int y = 0; y < n[1]; ++y)
      for (int x = 0; x < n[0]; ++x) {
        if (!bounds.may_straddle(first[0][x], first[1][y], first[2][z], s.iso)) continue;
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
