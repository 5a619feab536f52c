// The spline fit's inner kernel: a sample's field derivatives up to third order from its block
// of (degree + 1)^3 coefficients (contract), and the transpose, which adds a weighted set of
// derivatives back into the block (expand). They are most of a mesh's load time, so they are
// written for the vector units: explicit 4-lane vectors (one AVX2 register of doubles) over the
// 4 derivative orders of one axis, or along a block row where expand adds into it; the block
// size is a compile-time constant (one instantiation per degree), loops are unrolled, and
// blocks are read and written in place as rows of the grid.
#pragma once

#include <cstddef>

#include "ridges/cpu_clones.hpp"
#include "ridges/field/coefficient_source.hpp"
#include "ridges/field/knot_vector.hpp"

namespace ridges::fit_kernel {

constexpr int kMaxN = kMaxDegree + 1;
constexpr int kOrders = 4;  // value, first, second and third derivatives

// Per sample: the first coefficient of its block and, per axis, the n basis functions and their
// first three derivatives (computed once; every iteration reuses them). Not initialised: the fit
// writes the n entries it reads, and an array of them is large (zeroing it first was slow).
struct SampleBasis {
  Index3 first;
  double b[3][kOrders][kMaxN];  // [axis][order][function]
  double x[kMaxN][kOrders];     // b[0] transposed: [function][order]
};

using Derivatives = double[kOrders][kOrders][kOrders];  // [a][b][c]: d/dx^a dy^b dz^c

// Where a block lies in a grid laid out x fastest: row (j, k) of the block starts at
// base + j * y_stride + k * z_stride and holds n consecutive coefficients.
struct BlockRows {
  std::size_t y_stride = 0, z_stride = 0;
  std::size_t offset(const Index3& first) const {
    return static_cast<std::size_t>(first[0]) + static_cast<std::size_t>(first[1]) * y_stride +
           static_cast<std::size_t>(first[2]) * z_stride;
  }
};

// The 20 d[a][b][c] with a + b + c <= 3; the other entries are not written.
void contract(const double* grid, const BlockRows& rows, const SampleBasis& s, int n,
              Derivatives& d);

// grid[block] += the transpose of contract applied to g (g's entries with a + b + c > 3 are
// not read). Not thread-safe for overlapping blocks.
void expand(const Derivatives& g, const SampleBasis& s, int n, const BlockRows& rows, double* grid);

}  // namespace ridges::fit_kernel
