#include "ridges/extract/surface_cells.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <sstream>

#include "ridges/extract/cancel.hpp"

namespace ridges {

SurfaceCells find_surface_cells(const Surface& s, const std::atomic<bool>* cancel) {
  const BSplineField& f = *s.field;
  const Index3 n = f.num_cells();
  const Index3 deg = f.degree();
  SurfaceCells out;
  out.total = static_cast<long long>(n[0]) * n[1] * n[2];

  // Per z-layer: the cells whose coefficient block straddles iso (the B-spline coefficients of a
  // cell also bound it, and cost no extraction), then confirmed with the tighter Bezier range.
  std::vector<std::vector<Index3>> layers(n[2]);
  std::vector<double> layer_min(n[2], std::numeric_limits<double>::infinity());
  std::vector<double> layer_max(n[2], -std::numeric_limits<double>::infinity());
  tbb::parallel_for(0, n[2], [&](int z) {
    check_cancel(cancel);
    std::vector<double> block(static_cast<std::size_t>(deg[0] + 1) * (deg[1] + 1) * (deg[2] + 1));
    for (int y = 0; y < n[1]; ++y)
      for (int x = 0; x < n[0]; ++x) {
        Index3 first;
        const Index3 cell{x, y, z};
        for (int a = 0; a < 3; ++a) first[a] = f.knots(a).cell_span(cell[a]) - deg[a];
        f.coefficients().gather(first, {deg[0] + 1, deg[1] + 1, deg[2] + 1}, block.data());
        const auto [lo, hi] = std::minmax_element(block.begin(), block.end());
        layer_min[z] = std::min(layer_min[z], *lo);
        layer_max[z] = std::max(layer_max[z], *hi);
        if (!(*lo <= s.iso && s.iso <= *hi)) continue;
        const BezierCell bc = f.bezier_cell(cell);
        if (bc.min <= s.iso && s.iso <= bc.max) layers[z].push_back(cell);
      }
  });
  out.field_min = *std::min_element(layer_min.begin(), layer_min.end());
  out.field_max = *std::max_element(layer_max.begin(), layer_max.end());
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
