#include "basis_contraction.hpp"

#include <cstring>

namespace ridges::fit_kernel {

namespace {

// Explicit 4-lane vectors (GCC and clang vector extensions): one AVX2 register in the x86-64-v3
// clone, two SSE2 registers in the baseline one. Written as plain loops over arrays, GCC packed
// lanes from different rows and spilled (the transposition cost more than the arithmetic).
// (-Wpsabi: these vectors never cross a call; every helper is inlined.)
#pragma GCC diagnostic ignored "-Wpsabi"
using v4 = double __attribute__((vector_size(32)));
using v2 = double __attribute__((vector_size(16)));

// Every loop below is unrolled in full (GCC's unroll pragma; about 7 % over -O3's choice).
#define RIDGES_KERNEL_INLINE inline __attribute__((always_inline))

RIDGES_KERNEL_INLINE v4 load4(const double* p) {
  v4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
RIDGES_KERNEL_INLINE v4 splat(double x) {
  return v4{x, x, x, x};
}

// A block row of N (4..8) coefficients, x_0..x_{N-1}, as two vectors: lo holds 0..3, hi holds
// 4..N-1 and zeros. Loads and stores touch exactly N doubles: past a row's end the grid goes on
// with other rows, which another thread may be writing.
struct Row {
  v4 lo, hi;
};

template <int N>
RIDGES_KERNEL_INLINE Row load_row(const double* p) {
  Row r{load4(p), v4{}};
  if constexpr (N == 8) {
    r.hi = load4(p + 4);
  } else if constexpr (N >= 6) {
    v2 t;
    std::memcpy(&t, p + 4, sizeof t);
    r.hi = __builtin_shufflevector(t, v2{}, 0, 1, 2, 3);
    if constexpr (N == 7) r.hi[2] = p[6];
  } else if constexpr (N == 5) {
    r.hi[0] = p[4];
  }
  return r;
}

template <int N>
RIDGES_KERNEL_INLINE void add_row(double* p, const Row& d) {
  const v4 lo = load4(p) + d.lo;
  std::memcpy(p, &lo, sizeof lo);
  if constexpr (N == 8) {
    const v4 hi = load4(p + 4) + d.hi;
    std::memcpy(p + 4, &hi, sizeof hi);
  } else if constexpr (N >= 6) {
    v2 t;
    std::memcpy(&t, p + 4, sizeof t);
    t += __builtin_shufflevector(d.hi, d.hi, 0, 1);
    std::memcpy(p + 4, &t, sizeof t);
    if constexpr (N == 7) p[6] += d.hi[2];
  } else if constexpr (N == 5) {
    p[4] += d.hi[0];
  }
}

// d[a][b][c] = sum_ijk c(i, j, k) x_a(i) y_b(j) z_c(k), in three passes with the 4 orders a in
// one vector: along x per row, then along y, then along z.
template <int N>
RIDGES_KERNEL_INLINE void contract_n(const double* block, const BlockRows& rows,
                                     const SampleBasis& s, Derivatives& d) {
  v4 x[N];  // x[i]: the 4 orders of x_a(i)
#pragma GCC unroll 8
  for (int i = 0; i < N; ++i) x[i] = load4(s.x[i]);
  // t2[k][b] = sum_j y_b(j) sum_i c(i, j, k) x(i)
  v4 t2[N][kOrders];
#pragma GCC unroll 8
  for (int k = 0; k < N; ++k) {
    v4 acc[kOrders] = {};
#pragma GCC unroll 8
    for (int j = 0; j < N; ++j) {
      const double* row = block + j * rows.y_stride + k * rows.z_stride;
      v4 t1 = splat(row[0]) * x[0];
#pragma GCC unroll 8
      for (int i = 1; i < N; ++i) t1 += splat(row[i]) * x[i];
#pragma GCC unroll 8
      for (int b = 0; b < kOrders; ++b) acc[b] += splat(s.b[1][b][j]) * t1;
    }
#pragma GCC unroll 8
    for (int b = 0; b < kOrders; ++b) t2[k][b] = acc[b];
  }
  // d[.][b][c] = sum_k t2[k][b] z_c(k), only where a + b + c <= 3 (the rest is not written).
#pragma GCC unroll 8
  for (int b = 0; b < kOrders; ++b) {
#pragma GCC unroll 8
    for (int c = 0; b + c < kOrders; ++c) {
      v4 acc = t2[0][b] * splat(s.b[2][c][0]);
#pragma GCC unroll 8
      for (int k = 1; k < N; ++k) acc += t2[k][b] * splat(s.b[2][c][k]);
#pragma GCC unroll 8
      for (int a = 0; a + b + c < kOrders; ++a) d[a][b][c] = acc[a];
    }
  }
}

// The transpose: block(i, j, k) += sum_abc g[a][b][c] x_a(i) y_b(j) z_c(k), along z first
// (vectors over a), then x (vectors along the row), then y, adding whole rows.
template <int N>
RIDGES_KERNEL_INLINE void expand_n(const Derivatives& g, const SampleBasis& s,
                                   const BlockRows& rows, double* block) {
  v4 gv[kOrders][kOrders];  // [b][c]: the 4 orders a of g[a][b][c]
#pragma GCC unroll 8
  for (int b = 0; b < kOrders; ++b) {
#pragma GCC unroll 8
    for (int c = 0; b + c < kOrders; ++c) {
#pragma GCC unroll 8
      for (int a = 0; a < kOrders; ++a) gv[b][c][a] = a + b + c < kOrders ? g[a][b][c] : 0.0;
    }
  }
  Row x[kOrders];  // x[a]: x_a(i) along the row
#pragma GCC unroll 8
  for (int a = 0; a < kOrders; ++a) x[a] = load_row<N>(s.b[0][a]);
#pragma GCC unroll 8
  for (int k = 0; k < N; ++k) {
    // u2[b][a] = sum_c g[a][b][c] z_c(k)
    double u2[kOrders][kOrders];
#pragma GCC unroll 8
    for (int b = 0; b < kOrders; ++b) {
      v4 acc = gv[b][0] * splat(s.b[2][0][k]);
#pragma GCC unroll 8
      for (int c = 1; b + c < kOrders; ++c) acc += gv[b][c] * splat(s.b[2][c][k]);
      std::memcpy(u2[b], &acc, sizeof acc);
    }
    // w[b] = sum_a u2[b][a] x_a (a row), only where a + b <= 3
    Row w[kOrders];
#pragma GCC unroll 8
    for (int b = 0; b < kOrders; ++b) {
      w[b].lo = splat(u2[b][0]) * x[0].lo;
      w[b].hi = splat(u2[b][0]) * x[0].hi;
#pragma GCC unroll 8
      for (int a = 1; a + b < kOrders; ++a) {
        w[b].lo += splat(u2[b][a]) * x[a].lo;
        w[b].hi += splat(u2[b][a]) * x[a].hi;
      }
    }
#pragma GCC unroll 8
    for (int j = 0; j < N; ++j) {
      Row r{splat(s.b[1][0][j]) * w[0].lo, splat(s.b[1][0][j]) * w[0].hi};
#pragma GCC unroll 8
      for (int b = 1; b < kOrders; ++b) {
        r.lo += splat(s.b[1][b][j]) * w[b].lo;
        r.hi += splat(s.b[1][b][j]) * w[b].hi;
      }
      add_row<N>(block + j * rows.y_stride + k * rows.z_stride, r);
    }
  }
}

}  // namespace

RIDGES_CPU_CLONES void contract(const double* grid, const BlockRows& rows, const SampleBasis& s,
                                int n, Derivatives& d) {
  const double* block = grid + rows.offset(s.first);
  switch (n) {
    case 4:
      return contract_n<4>(block, rows, s, d);
    case 5:
      return contract_n<5>(block, rows, s, d);
    case 6:
      return contract_n<6>(block, rows, s, d);
    case 7:
      return contract_n<7>(block, rows, s, d);
    default:
      return contract_n<8>(block, rows, s, d);
  }
}

RIDGES_CPU_CLONES void expand(const Derivatives& g, const SampleBasis& s, int n,
                              const BlockRows& rows, double* grid) {
  double* block = grid + rows.offset(s.first);
  switch (n) {
    case 4:
      return expand_n<4>(g, s, rows, block);
    case 5:
      return expand_n<5>(g, s, rows, block);
    case 6:
      return expand_n<6>(g, s, rows, block);
    case 7:
      return expand_n<7>(g, s, rows, block);
    default:
      return expand_n<8>(g, s, rows, block);
  }
}

}  // namespace ridges::fit_kernel
