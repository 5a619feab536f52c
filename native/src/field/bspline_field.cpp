#include "ridges/field/bspline_field.hpp"

#include <algorithm>
#include <string>

#include "ridges/cpu_clones.hpp"
#include "ridges/error.hpp"

namespace ridges {

namespace {
constexpr int kMaxOrder = KnotVector::kMaxDerivative;
constexpr int kOrder = kMaxDegree + 1;  // largest number of basis functions acting on a span
}  // namespace

BSplineField::BSplineField(std::array<KnotVector, 3> knots,
                           std::shared_ptr<const CoefficientSource> coefficients)
    : knots_(std::move(knots)), coefficients_(std::move(coefficients)) {
  static const char* const axes[] = {"x", "y", "z"};
  if (!coefficients_) throw Error("B-spline field has no coefficients");
  dense_ = coefficients_->dense_values();
  const Index3 n = coefficients_->size();
  for (int a = 0; a < 3; ++a) {
    const int p = knots_[a].degree();
    if (p < kMinFieldDegree || p > kMaxDegree)
      throw Error(std::string("B-spline degree ") + std::to_string(p) + " along " + axes[a] +
                  " is out of range " + std::to_string(kMinFieldDegree) + ".." +
                  std::to_string(kMaxDegree));
    if (knots_[a].num_coefficients() != n[a])
      throw Error(std::string("knot vector along ") + axes[a] + " expects " +
                  std::to_string(knots_[a].num_coefficients()) + " coefficients, the grid has " +
                  std::to_string(n[a]));
    domain_.lo[a] = knots_[a].lo();
    domain_.hi[a] = knots_[a].hi();
    for (int c = 0; c < knots_[a].num_cells(); ++c) {
      const std::vector<double> m = knots_[a].bezier_extraction(knots_[a].cell_span(c));
      extraction_[a].insert(extraction_[a].end(), m.begin(), m.end());
    }
  }
}

Index3 BSplineField::degree() const {
  return {knots_[0].degree(), knots_[1].degree(), knots_[2].degree()};
}

Index3 BSplineField::num_cells() const {
  return {knots_[0].num_cells(), knots_[1].num_cells(), knots_[2].num_cells()};
}

namespace {

// Contracts the coefficient block c (nx x ny x nz, x fastest) with the per-axis basis
// derivatives, one axis at a time, keeping only orders a + b + c <= mo (mixed or high degrees).
void contract(const double* c, const double (*basis)[(kMaxOrder + 1) * kOrder], int mo, int nx,
              int ny, int nz, FieldJet& jet) {
  double t1[(kMaxOrder + 1) * kOrder * kOrder];  // [a][k][j]
  for (int a = 0; a <= mo; ++a) {
    const double* bx = basis[0] + a * nx;
    for (int kj = 0; kj < nz * ny; ++kj) {
      const double* row = c + nx * kj;
      double s = 0;
      for (int i = 0; i < nx; ++i) s += row[i] * bx[i];
      t1[a * nz * ny + kj] = s;
    }
  }
  double t2[(kMaxOrder + 1) * (kMaxOrder + 1) * kOrder];  // [a][b][k]
  for (int a = 0; a <= mo; ++a)
    for (int b = 0; a + b <= mo; ++b) {
      const double* by = basis[1] + b * ny;
      for (int k = 0; k < nz; ++k) {
        const double* row = t1 + (a * nz + k) * ny;
        double s = 0;
        for (int j = 0; j < ny; ++j) s += row[j] * by[j];
        t2[(a * (kMaxOrder + 1) + b) * kOrder + k] = s;
      }
    }
  for (int a = 0; a <= mo; ++a)
    for (int b = 0; a + b <= mo; ++b) {
      const double* row = t2 + (a * (kMaxOrder + 1) + b) * kOrder;
      for (int cz = 0; a + b + cz <= mo; ++cz) {
        const double* bz = basis[2] + cz * nz;
        double s = 0;
        for (int k = 0; k < nz; ++k) s += row[k] * bz[k];
        jet(a, b, cz) = s;
      }
    }
}

// The same contraction with every size fixed, reading an N x N x N block in place (x stride 1,
// y stride sy, z stride sz): each coefficient is read once for all orders, and sums run in the
// same order as above. Evaluation is a third of a CT head's run (the gather's copy alone was
// 9 %).
template <int N, int MO>
inline __attribute__((always_inline)) void contract_fixed(
    const double* c, std::ptrdiff_t sy, std::ptrdiff_t sz,
    const double (*basis)[(kMaxOrder + 1) * kOrder], FieldJet& jet) {
  const double *bx = basis[0], *by = basis[1], *bz = basis[2];
  double t1[N][N][MO + 1];  // [k][j][a]
  for (int k = 0; k < N; ++k)
    for (int j = 0; j < N; ++j) {
      const double* row = c + j * sy + k * sz;
      double acc[MO + 1] = {};
      for (int i = 0; i < N; ++i)
        for (int a = 0; a <= MO; ++a) acc[a] += row[i] * bx[a * N + i];
      for (int a = 0; a <= MO; ++a) t1[k][j][a] = acc[a];
    }
  double t2[N][MO + 1][MO + 1];  // [k][a][b]
  for (int k = 0; k < N; ++k)
    for (int a = 0; a <= MO; ++a) {
      double acc[MO + 1] = {};
      for (int j = 0; j < N; ++j)
        for (int b = 0; a + b <= MO; ++b) acc[b] += t1[k][j][a] * by[b * N + j];
      for (int b = 0; a + b <= MO; ++b) t2[k][a][b] = acc[b];
    }
  for (int a = 0; a <= MO; ++a)
    for (int b = 0; a + b <= MO; ++b) {
      double acc[MO + 1] = {};
      for (int k = 0; k < N; ++k)
        for (int cz = 0; a + b + cz <= MO; ++cz) acc[cz] += t2[k][a][b] * bz[cz * N + k];
      for (int cz = 0; a + b + cz <= MO; ++cz) jet(a, b, cz) = acc[cz];
    }
}

template <int N>
inline __attribute__((always_inline)) void contract_fixed(
    int mo, const double* c, std::ptrdiff_t sy, std::ptrdiff_t sz,
    const double (*basis)[(kMaxOrder + 1) * kOrder], FieldJet& jet) {
  switch (mo) {
    case 0:
      return contract_fixed<N, 0>(c, sy, sz, basis, jet);
    case 1:
      return contract_fixed<N, 1>(c, sy, sz, basis, jet);
    case 2:
      return contract_fixed<N, 2>(c, sy, sz, basis, jet);
    case 3:
      return contract_fixed<N, 3>(c, sy, sz, basis, jet);
    default:
      return contract_fixed<N, 4>(c, sy, sz, basis, jet);
  }
}

// A cell's Bezier coefficients into `out` (x fastest) from its nx * ny * nz B-spline
// coefficients (read with strides sy, sz): the per-axis extraction matrices m, one axis at a
// time, out[i] = sum_q M[i][q] in[q] along each line of the block. `scratch` is of the block's
// size and may be `in` (the first pass has read it by then); `out` may not. Inlined with constant
// sizes (bezier_range) the loops are unrolled.
inline void bezier_passes(const double* in, std::ptrdiff_t sy, std::ptrdiff_t sz, int nx, int ny,
                          int nz, const double* const m[3], double* scratch, double* out) {
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      const double* row = in + j * sy + k * sz;
      double* to = &out[(static_cast<std::size_t>(k) * ny + j) * nx];
      for (int i = 0; i < nx; ++i) {
        double sum = 0;
        for (int q = 0; q < nx; ++q) sum += m[0][i * nx + q] * row[q];
        to[i] = sum;
      }
    }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        double sum = 0;
        for (int q = 0; q < ny; ++q)
          sum += m[1][j * ny + q] * out[(static_cast<std::size_t>(k) * ny + q) * nx + i];
        scratch[(static_cast<std::size_t>(k) * ny + j) * nx + i] = sum;
      }
  const std::size_t layer = static_cast<std::size_t>(nx) * ny;
  for (int k = 0; k < nz; ++k)
    for (std::size_t ij = 0; ij < layer; ++ij) {
      double sum = 0;
      for (int q = 0; q < nz; ++q) sum += m[2][k * nz + q] * scratch[q * layer + ij];
      out[k * layer + ij] = sum;
    }
}

template <int N>
std::pair<double, double> bezier_range_fixed(const double* in, std::ptrdiff_t sy, std::ptrdiff_t sz,
                                             const double* const m[3]) {
  double scratch[N * N * N], out[N * N * N];
  bezier_passes(in, sy, sz, N, N, N, m, scratch, out);
  const auto [lo, hi] = std::minmax_element(out, out + N * N * N);
  return {*lo, *hi};
}

}  // namespace

RIDGES_CPU_CLONES FieldJet BSplineField::evaluate(Vec3 p, int max_order) const {
  const int mo = std::clamp(max_order, 0, kMaxOrder);
  const int px = knots_[0].degree(), py = knots_[1].degree(), pz = knots_[2].degree();
  const int nx = px + 1, ny = py + 1, nz = pz + 1;

  // Basis functions and derivatives per axis: basis[a][k * (p+1) + j].
  double basis[3][(kMaxOrder + 1) * kOrder];
  Index3 first;
  for (int a = 0; a < 3; ++a) {
    const KnotVector& kv = knots_[a];
    const int cell = kv.find_cell(p[a]);
    kv.basis_derivatives(cell, p[a], mo, basis[a]);
    first[a] = kv.cell_span(cell) - kv.degree();
  }
  FieldJet jet;
  if (px == py && py == pz && px >= 3) {
    double block[kOrder * kOrder * kOrder];
    std::ptrdiff_t sy, sz;
    const double* c = cube_at(first, nx, block, sy, sz);
    if (px == 3) contract_fixed<4>(mo, c, sy, sz, basis, jet);
    if (px == 4) contract_fixed<5>(mo, c, sy, sz, basis, jet);
    if (px == 5) contract_fixed<6>(mo, c, sy, sz, basis, jet);
    if (px == 6) contract_fixed<7>(mo, c, sy, sz, basis, jet);
    if (px == 7) contract_fixed<8>(mo, c, sy, sz, basis, jet);
    return jet;
  }
  double c[kOrder * kOrder * kOrder];
  coefficients_->gather(first, {nx, ny, nz}, c);
  contract(c, basis, mo, nx, ny, nz, jet);
  return jet;
}

const double* BSplineField::cube_at(Index3 first, int n, double* block, std::ptrdiff_t& sy,
                                    std::ptrdiff_t& sz) const {
  // Dense coefficients (every grid and fit the tool makes, most VDB grids) are read in place,
  // with the array's strides (the knot vectors count its coefficients, checked on
  // construction); sparse stores (large sparse VDB trees) are gathered into the block.
  if (dense_) {
    sy = knots_[0].num_coefficients();
    sz = sy * knots_[1].num_coefficients();
    return dense_->data() + first[0] + sy * first[1] + sz * first[2];
  }
  sy = n;
  sz = static_cast<std::ptrdiff_t>(n) * n;
  coefficients_->gather(first, {n, n, n}, block);
  return block;
}

Box BSplineField::cell_box(Index3 cell) const {
  Box box;
  for (int a = 0; a < 3; ++a) {
    const KnotVector& kv = knots_[a];
    if (cell[a] < 0 || cell[a] >= kv.num_cells())
      throw Error("cell index " + std::to_string(cell[a]) + " is out of range");
    const int span = kv.cell_span(cell[a]);
    box.lo[a] = kv.knots()[span];
    box.hi[a] = kv.knots()[span + 1];
  }
  return box;
}

std::pair<double, double> BSplineField::bezier_range(Index3 cell) const {
  const int px = knots_[0].degree();
  if (!(px == knots_[1].degree() && px == knots_[2].degree() && px >= 3 && px <= 5)) {
    const BezierCell bc = bezier_cell(cell);
    return {bc.min, bc.max};
  }
  cell_box(cell);  // checks the index
  const int n = px + 1;
  const double* m[3];
  Index3 first;
  for (int a = 0; a < 3; ++a) {
    first[a] = knots_[a].cell_span(cell[a]) - px;
    m[a] = extraction_[a].data() + static_cast<std::size_t>(cell[a]) * n * n;
  }
  double block[kOrder * kOrder * kOrder];
  std::ptrdiff_t sy, sz;
  const double* c = cube_at(first, n, block, sy, sz);
  if (px == 3) return bezier_range_fixed<4>(c, sy, sz, m);
  if (px == 4) return bezier_range_fixed<5>(c, sy, sz, m);
  return bezier_range_fixed<6>(c, sy, sz, m);
}

BezierCell BSplineField::bezier_cell(Index3 cell) const {
  BezierCell out;
  out.box = cell_box(cell);  // checks the index
  const double* m[3];
  Index3 first, n;
  for (int a = 0; a < 3; ++a) {
    const KnotVector& kv = knots_[a];
    const int span = kv.cell_span(cell[a]);
    out.degree[a] = kv.degree();
    first[a] = span - kv.degree();
    n[a] = kv.degree() + 1;
    m[a] = extraction_[a].data() + static_cast<std::size_t>(cell[a]) * n[a] * n[a];
  }
  const std::size_t size = static_cast<std::size_t>(n[0]) * n[1] * n[2];
  std::vector<double> c(size);
  out.coefficients.resize(size);
  coefficients_->gather(first, n, c.data());
  bezier_passes(c.data(), n[0], static_cast<std::ptrdiff_t>(n[0]) * n[1], n[0], n[1], n[2], m,
                c.data(), out.coefficients.data());
  const auto [lo, hi] = std::minmax_element(out.coefficients.begin(), out.coefficients.end());
  out.min = *lo;
  out.max = *hi;
  return out;
}

}  // namespace ridges
