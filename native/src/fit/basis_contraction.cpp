#include "basis_contraction.hpp"

namespace ridges::fit_kernel {

namespace {

template <int N>
inline __attribute__((always_inline)) void contract_n(const double* block, const BlockRows& rows,
                                                      const SampleBasis& s, Derivatives& d) {
  // t1[k][j][a] = sum_i c(i, j, k) x_a(i)
  double t1[N][N][kOrders];
  for (int k = 0; k < N; ++k)
    for (int j = 0; j < N; ++j) {
      const double* row = block + j * rows.y_stride + k * rows.z_stride;
      double acc[kOrders] = {};
      for (int i = 0; i < N; ++i)
        for (int a = 0; a < kOrders; ++a) acc[a] += row[i] * s.x[i][a];
      for (int a = 0; a < kOrders; ++a) t1[k][j][a] = acc[a];
    }
  // t2[k][b][a] = sum_j t1[k][j][a] y_b(j)
  double t2[N][kOrders][kOrders];
  for (int k = 0; k < N; ++k)
    for (int b = 0; b < kOrders; ++b) {
      double acc[kOrders] = {};
      for (int j = 0; j < N; ++j)
        for (int a = 0; a < kOrders; ++a) acc[a] += t1[k][j][a] * s.b[1][b][j];
      for (int a = 0; a < kOrders; ++a) t2[k][b][a] = acc[a];
    }
  // d[a][b][c] = sum_k t2[k][b][a] z_c(k)
  for (int c = 0; c < kOrders; ++c)
    for (int b = 0; b < kOrders; ++b) {
      double acc[kOrders] = {};
      for (int k = 0; k < N; ++k)
        for (int a = 0; a < kOrders; ++a) acc[a] += t2[k][b][a] * s.b[2][c][k];
      for (int a = 0; a < kOrders; ++a) d[a][b][c] = acc[a];
    }
}

template <int N>
inline __attribute__((always_inline)) void expand_n(const Derivatives& g, const SampleBasis& s,
                                                    const BlockRows& rows, double* block) {
  // u2[k][b][a] = sum_c g[a][b][c] z_c(k)
  double gt[kOrders][kOrders][kOrders];  // [b][c][a]
  for (int a = 0; a < kOrders; ++a)
    for (int b = 0; b < kOrders; ++b)
      for (int c = 0; c < kOrders; ++c) gt[b][c][a] = g[a][b][c];
  double u2[N][kOrders][kOrders];
  for (int k = 0; k < N; ++k)
    for (int b = 0; b < kOrders; ++b) {
      double acc[kOrders] = {};
      for (int c = 0; c < kOrders; ++c)
        for (int a = 0; a < kOrders; ++a) acc[a] += gt[b][c][a] * s.b[2][c][k];
      for (int a = 0; a < kOrders; ++a) u2[k][b][a] = acc[a];
    }
  // u1[k][j][a] = sum_b u2[k][b][a] y_b(j); row(j, k)[i] += sum_a u1[k][j][a] x_a(i)
  for (int k = 0; k < N; ++k)
    for (int j = 0; j < N; ++j) {
      double u1[kOrders] = {};
      for (int b = 0; b < kOrders; ++b)
        for (int a = 0; a < kOrders; ++a) u1[a] += u2[k][b][a] * s.b[1][b][j];
      double* row = block + j * rows.y_stride + k * rows.z_stride;
      for (int i = 0; i < N; ++i) {
        double sum = 0;
        for (int a = 0; a < kOrders; ++a) sum += u1[a] * s.x[i][a];
        row[i] += sum;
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
