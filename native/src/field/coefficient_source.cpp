#include "ridges/field/coefficient_source.hpp"

#include <cmath>
#include <cstring>
#include <string>

#include "ridges/error.hpp"

namespace ridges {

DenseCoefficients::DenseCoefficients(Index3 size, std::vector<double> values)
    : size_(size), values_(std::move(values)) {
  if (size[0] <= 0 || size[1] <= 0 || size[2] <= 0)
    throw Error("coefficient grid size must be positive");
  const std::size_t expected = static_cast<std::size_t>(size[0]) * size[1] * size[2];
  if (values_.size() != expected)
    throw Error("coefficient grid " + std::to_string(size[0]) + "x" + std::to_string(size[1]) +
                "x" + std::to_string(size[2]) + " needs " + std::to_string(expected) +
                " values, got " + std::to_string(values_.size()));
  for (std::size_t i = 0; i < values_.size(); ++i)
    if (!std::isfinite(values_[i])) {
      const std::size_t x = i % size[0], y = (i / size[0]) % size[1], z = i / size[0] / size[1];
      throw Error("grid value at (" + std::to_string(x) + ", " + std::to_string(y) + ", " +
                  std::to_string(z) + ") is not finite");
    }
}

void DenseCoefficients::gather(Index3 first, Index3 count, double* out) const {
  const std::size_t nx = size_[0], ny = size_[1];
  for (int k = 0; k < count[2]; ++k)
    for (int j = 0; j < count[1]; ++j) {
      const double* row = values_.data() + first[0] + nx * (first[1] + j + ny * (first[2] + k));
      std::memcpy(out, row, sizeof(double) * count[0]);
      out += count[0];
    }
}

}  // namespace ridges
