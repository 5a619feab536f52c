#include "ridges/extract/surface_cells.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <sstream>

namespace ridges {

SurfaceCells find_surface_cells(const Surface& s, const RunControl& control) {
  const BSplineField& f = *s.field;
  const Index3 n = f.num_cells();
  const Index3 deg = f.degree();
  SurfaceCells out;
  out.total = static_cast<long long>(n[0]) * n[1] * n[2];

  // A cell can hold the surface only if its coefficient block (the B-spline coefficients of a
  // cell also bound it, and cost no extraction) straddles iso; confirmed with the tighter Bezier
  // range. Sparse stores name the cells worth looking at; dense ones are scanned layer by layer.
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
    const BezierCell bc = f.bezier_cell(cell);
    if (bc.min <= s.iso && s.iso <= bc.max) layers[layer].push_back(cell);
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
  // A constant field straddles its own value everywhere: every cell would be kept and every
  // "ridge" would be rounding noise.
  if (out.field_min == out.field_max) {
    std::ostringstream msg;
    msg << "the field is constant (every value is " << out.field_min << "): it has no surface";
    throw Error(msg.str());
  }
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

}  // namespace ridges
