// The mesh fit's inner kernel (native/src/fit/basis_contraction.hpp) against the triple sums it
// stands for, at every block size: contract gives sum_ijk c(i, j, k) x_a(i) y_b(j) z_c(k) for
// a + b + c <= 3, and expand adds exactly its transpose into the block and nothing around it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "fit/basis_contraction.hpp"

namespace ridges::fit_kernel {
namespace {

struct Case {
  Index3 size{11, 10, 12};  // a grid larger than any block, so a block has neighbours
  BlockRows rows;
  SampleBasis s;
  std::vector<double> grid;
};

Case random_case(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Case c;
  c.rows.y_stride = static_cast<std::size_t>(c.size[0]);
  c.rows.z_stride = c.rows.y_stride * static_cast<std::size_t>(c.size[1]);
  c.grid.resize(c.rows.z_stride * static_cast<std::size_t>(c.size[2]));
  for (double& v : c.grid) v = u(rng);
  for (int a = 0; a < 3; ++a)
    c.s.first[a] = std::uniform_int_distribution<int>(0, c.size[a] - n)(rng);
  for (int axis = 0; axis < 3; ++axis)
    for (int o = 0; o < kOrders; ++o)
      for (int j = 0; j < kMaxN; ++j) c.s.b[axis][o][j] = j < n ? u(rng) : NAN;  // unused: NaN
  for (int j = 0; j < kMaxN; ++j)
    for (int o = 0; o < kOrders; ++o) c.s.x[j][o] = c.s.b[0][o][j];
  return c;
}

double coefficient(const Case& c, const std::vector<double>& grid, int i, int j, int k) {
  return grid[c.rows.offset({c.s.first[0] + i, c.s.first[1] + j, c.s.first[2] + k})];
}

TEST(FitKernel, ContractIsTheTripleSumAndExpandItsTranspose) {
  std::mt19937 rng(7);
  for (int n = 4; n <= kMaxN; ++n)
    for (int trial = 0; trial < 20; ++trial) {
      SCOPED_TRACE("block size " + std::to_string(n) + ", trial " + std::to_string(trial));
      Case c = random_case(n, rng);
      Derivatives d;
      contract(c.grid.data(), c.rows, c.s, n, d);
      Derivatives g;
      for (int a = 0; a < kOrders; ++a)
        for (int b = 0; b < kOrders; ++b)
          for (int cc = 0; cc < kOrders; ++cc) {
            if (a + b + cc >= kOrders) {
              g[a][b][cc] = NAN;  // not read
              continue;
            }
            double sum = 0;
            for (int k = 0; k < n; ++k)
              for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i)
                  sum += coefficient(c, c.grid, i, j, k) * c.s.b[0][a][i] * c.s.b[1][b][j] *
                         c.s.b[2][cc][k];
            EXPECT_NEAR(d[a][b][cc], sum, 1e-12) << a << b << cc;
            g[a][b][cc] = std::uniform_real_distribution<double>(-1, 1)(rng);
          }

      std::vector<double> out = c.grid;
      expand(g, c.s, n, c.rows, out.data());
      for (int k = 0; k < c.size[2]; ++k)
        for (int j = 0; j < c.size[1]; ++j)
          for (int i = 0; i < c.size[0]; ++i) {
            const int li = i - c.s.first[0], lj = j - c.s.first[1], lk = k - c.s.first[2];
            const std::size_t at = c.rows.offset({i, j, k});
            double add = 0;
            if (li >= 0 && li < n && lj >= 0 && lj < n && lk >= 0 && lk < n)
              for (int a = 0; a < kOrders; ++a)
                for (int b = 0; a + b < kOrders; ++b)
                  for (int cc = 0; a + b + cc < kOrders; ++cc)
                    add += g[a][b][cc] * c.s.b[0][a][li] * c.s.b[1][b][lj] * c.s.b[2][cc][lk];
            ASSERT_NEAR(out[at], c.grid[at] + add, 1e-12) << i << " " << j << " " << k;
          }
    }
}

}  // namespace
}  // namespace ridges::fit_kernel
