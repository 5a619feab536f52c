#include "ridges/fit/band_coefficients.hpp"

#include "ridges/error.hpp"

namespace ridges {

BandCoefficients::BandCoefficients(Index3 size, std::vector<double> values,
                                   const std::vector<std::uint8_t>& band)
    : dense_(size, std::move(values)), band_(band) {
  if (band_.size() != dense_.values().size())
    throw Error("coefficient band does not match the coefficient grid");
}

std::optional<std::vector<Index3>> BandCoefficients::candidate_cells(Index3 degree) const {
  // Cell c reads coefficients c .. c + degree: spread the band toward lower indices, one axis
  // at a time.
  const Index3 n = dense_.size();
  std::vector<std::uint8_t> mark = band_;
  std::size_t stride = 1;
  for (int a = 0; a < 3; ++a) {
    std::vector<std::uint8_t> next(mark.size(), 0);
    for (std::size_t i = 0; i < mark.size(); ++i) {
      if (!mark[i]) continue;
      const int along = static_cast<int>((i / stride) % n[a]);
      for (int d = 0; d <= degree[a] && along - d >= 0; ++d) next[i - d * stride] = 1;
    }
    mark.swap(next);
    stride *= n[a];
  }
  std::vector<Index3> cells;
  const int cx = n[0] - degree[0], cy = n[1] - degree[1], cz = n[2] - degree[2];
  for (int z = 0; z < cz; ++z)
    for (int y = 0; y < cy; ++y)
      for (int x = 0; x < cx; ++x)
        if (mark[x + static_cast<std::size_t>(n[0]) * (y + static_cast<std::size_t>(n[1]) * z)])
          cells.push_back({x, y, z});
  return cells;
}

}  // namespace ridges
