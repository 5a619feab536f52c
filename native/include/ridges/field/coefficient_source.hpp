// Where a B-spline field's coefficients come from. The evaluator only asks for small blocks, so a
// dense array, a sparse OpenVDB tree or a generated function can all stand behind it.
#pragma once

#include <array>
#include <optional>
#include <vector>

namespace ridges {

using Index3 = std::array<int, 3>;

class CoefficientSource {
 public:
  virtual ~CoefficientSource() = default;
  // Number of coefficients along each axis.
  virtual Index3 size() const = 0;
  // Copies the block first .. first+count-1 (inside size()) into out, x fastest, then y, then z.
  // Called concurrently from many threads: must not modify shared state.
  virtual void gather(Index3 first, Index3 count, double* out) const = 0;
  // For sparse stores: the cells c (reading coefficients c .. c + degree per axis) that can
  // hold anything but the background; all others are uniform. Empty: every cell may.
  virtual std::optional<std::vector<Index3>> candidate_cells(Index3 degree) const {
    (void)degree;
    return std::nullopt;
  }
  // Stores that hold every coefficient in one array (size() layout, x fastest): evaluation reads
  // its blocks in place, and surface_cells bounds all cells at once with running minima instead
  // of gathering each block.
  virtual const std::vector<double>* dense_values() const { return nullptr; }
};

// Coefficients held in one dense array, x fastest.
class DenseCoefficients final : public CoefficientSource {
 public:
  // Throws ridges::Error if values.size() != nx*ny*nz or any value is not finite.
  DenseCoefficients(Index3 size, std::vector<double> values);

  Index3 size() const override { return size_; }
  void gather(Index3 first, Index3 count, double* out) const override;
  const std::vector<double>& values() const { return values_; }
  const std::vector<double>* dense_values() const override { return &values_; }

 private:
  Index3 size_;
  std::vector<double> values_;
};

}  // namespace ridges
