// A fitted field's coefficients: dense doubles, with only a band around the surface fitted. The
// band tells surface_cells which cells can hold the surface, as a sparse store would.
#pragma once

#include <cstdint>
#include <vector>

#include "ridges/field/coefficient_source.hpp"

namespace ridges {

class BandCoefficients final : public CoefficientSource {
 public:
  // `band` (same layout as values) marks the coefficients that may differ from the uniform
  // value outside it. Throws ridges::Error like DenseCoefficients.
  BandCoefficients(Index3 size, std::vector<double> values, const std::vector<std::uint8_t>& band);

  Index3 size() const override { return dense_.size(); }
  void gather(Index3 first, Index3 count, double* out) const override {
    dense_.gather(first, count, out);
  }
  // Cells whose coefficient block (c .. c + degree) touches the band.
  std::optional<std::vector<Index3>> candidate_cells(Index3 degree) const override;
  const std::vector<double>* dense_values() const override { return &dense_.values(); }

 private:
  DenseCoefficients dense_;
  std::vector<std::uint8_t> band_;
};

}  // namespace ridges
