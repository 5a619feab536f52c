#include "ridges/fit/spline_fit.hpp"

#include "basis_contraction.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <tuple>

#include "ridges/error.hpp"
#include "ridges/field/dense_grid.hpp"

namespace ridges {

namespace {

using fit_kernel::BlockRows;
using fit_kernel::Derivatives;
using fit_kernel::kMaxN;
using fit_kernel::kOrders;
using fit_kernel::SampleBasis;

// 3! / (a! b! c!): how often d^3 f / dx^a dy^b dz^c appears in the full third-derivative
// tensor, so that the penalty is its squared Frobenius norm (rotation invariant). (Only the
// tensor's tangential part, the surface's b0..b3 for a distance-like field, was tried too: it
// left the field's normal behaviour free and gave twice the spurious ridges on the rotated
// meshed ellipsoid.)
double multiplicity(int a, int b, int c) {
  static const double factorial[] = {1, 1, 2, 6};
  return 6.0 / (factorial[a] * factorial[b] * factorial[c]);
}

class FitProblem {
 public:
  // `control` is checked in every column of samples: at fine resolutions one pass over them
  // takes long enough for a user to notice (Esc in Blender).
  FitProblem(const FitGrid& grid, const std::vector<FitSample>& samples, const SplineFitOptions& o,
             const RunControl& control)
      : grid_(grid), control_(control), n_(grid.degree + 1) {
    const double h = grid.spacing;
    // In units of the feature scale, not of the knot spacing: the balance of the terms is then
    // the same on every level of the solver (with spacing^2, finer levels shrank the field).
    w_unit_ = o.unit_gradient * o.feature_scale * o.feature_scale;
    w_third_ = o.smoothness * std::pow(o.feature_scale / (2 * std::numbers::pi), 6);
    anchor_ = o.anchor * h * h;
    // Whole-grid images of the iterate and of N x: samples read and add their blocks as rows of
    // n_ neighbours (a lookup of each coefficient's slot took a third of the fit's time).
    rows_.y_stride = static_cast<std::size_t>(grid.size[0]);
    rows_.z_stride = rows_.y_stride * static_cast<std::size_t>(grid.size[1]);
    in_.assign(grid.values.size(), 0.0);
    out_.assign(grid.values.size(), 0.0);
    const Box box =
        grid_field_domain(DenseGrid{grid.size, {h, h, h}, grid.origin, {}}, grid.degree);
    for (int a = 0; a < 3; ++a)
      knots_.push_back(KnotVector::uniform(grid.degree, grid.size[a], box.lo[a], box.hi[a]));
    // Samples stored by column (a square of n_ x n_ block starts in y and z), and by block
    // within a column: every pass then reads samples and coefficients in memory order (in the
    // input's order, cache misses took a quarter of the fit's time). The order comes from the
    // blocks' first coefficients alone, so the basis values (a kilobyte per sample) are written
    // once, in place and in parallel: a zeroed array and a sorted copy of it cost the camel's
    // last fit 0.7 s, more than its diagonal and a fifth of its iterations (page faults are
    // slow on virtual machines).
    std::vector<Index3> cell(samples.size()), first(samples.size());
    tbb::parallel_for(std::size_t(0), samples.size(), [&](std::size_t i) {
      for (int a = 0; a < 3; ++a) {
        cell[i][a] = knots_[a].find_cell(samples[i].position[a]);
        first[i][a] = knots_[a].cell_span(cell[i][a]) - grid.degree;
      }
    });
    columns_y_ = grid.size[1] / n_ + 1;
    const int columns = columns_y_ * (grid.size[2] / n_ + 1);
    std::vector<std::size_t> order(samples.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const auto key = [&](std::size_t i) {
      const Index3& f = first[i];
      return std::make_tuple(column_of(f), f[2], f[1], f[0], i);
    };
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
    basis_.reset(new SampleBasis[order.size()]);  // written below, not zeroed first
    samples_.resize(order.size());
    tbb::parallel_for(std::size_t(0), order.size(), [&](std::size_t k) {
      const FitSample& sample = samples[order[k]];
      SampleBasis& s = basis_[k];
      double tmp[(KnotVector::kMaxDerivative + 1) * kMaxN];
      for (int a = 0; a < 3; ++a) {
        knots_[a].basis_derivatives(cell[order[k]][a], sample.position[a], kOrders - 1, tmp);
        for (int r = 0; r < kOrders; ++r)
          for (int j = 0; j < n_; ++j) s.b[a][r][j] = tmp[r * n_ + j];
        if (a == 0)
          for (int r = 0; r < kOrders; ++r)
            for (int j = 0; j < n_; ++j) s.x[j][r] = tmp[r * n_ + j];
      }
      s.first = first[order[k]];
      samples_[k] = sample;
    });
    column_start_.assign(columns + 1, 0);
    for (std::size_t k = 0; k < order.size(); ++k) ++column_start_[column_of(basis_[k].first) + 1];
    for (int c = 0; c < columns; ++c) column_start_[c + 1] += column_start_[c];
    // The unknowns are the free coefficients in some sample's block. The others' rows hold the
    // anchor alone and their right-hand side is 0, so they would stay at their start values
    // anyway: the camel's last fit solves for 108,067 of its band's 214,233 free coefficients,
    // with the same result to the bit (SplineFit.CoefficientsOutsideEverySamplesBlock...).
    std::vector<std::uint8_t> touched(grid.values.size(), 0);
    scatter([&](std::size_t i) {
      std::uint8_t* block = touched.data() + rows_.offset(basis_[i].first);
      for (int k = 0; k < n_; ++k)
        for (int j = 0; j < n_; ++j)
          std::fill_n(block + j * rows_.y_stride + k * rows_.z_stride, n_, std::uint8_t{1});
    });
    for (std::size_t i = 0; i < grid.values.size(); ++i)
      if (touched[i]) {
        touched_.push_back(i);
        if (grid.free[i]) free_.push_back(i);
      }
  }

  std::size_t unknowns() const { return free_.size(); }

  // y = N x (the normal equations' matrix on the free coefficients). Not thread-safe: one
  // problem, one caller (it uses the whole-grid buffers).
  void apply(const std::vector<double>& x, std::vector<double>& y) const {
    for (std::size_t i = 0; i < free_.size(); ++i) in_[free_[i]] = x[i];  // the rest stay 0
    accumulate(in_.data(), false);
    y.resize(free_.size());
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = out_[free_[i]] + anchor_ * x[i];
  }

  // -(gradient of the energy) at the start values: the right-hand side for the change.
  void right_hand_side(std::vector<double>& y) const {
    accumulate(grid_.values.data(), true);
    y.resize(free_.size());
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = -out_[free_[i]];
  }

  // Jacobi preconditioner: the diagonal of N. A block entry's diagonal is
  // sum over (a, b, c) of weight(a, b, c) x_a(i)^2 y_b(j)^2 z_c(k)^2, summed one axis at a time
  // (term by term it took a sixth of the camel's loading, ten iterations' worth).
  std::vector<double> diagonal() const {
    double weight[kOrders][kOrders][kOrders] = {};
    for (int a = 0; a < kOrders; ++a)
      for (int b = 0; a + b < kOrders; ++b)
        for (int c = 0; a + b + c < kOrders; ++c) {
          const int order = a + b + c;
          weight[a][b][c] = order == 0   ? 1.0
                            : order == 1 ? w_unit_
                            : order == 3 ? w_third_ * multiplicity(a, b, c)
                                         : 0.0;
        }
    std::fill(out_.begin(), out_.end(), 0.0);
    scatter([&](std::size_t i) {
      const SampleBasis& s = basis_[i];
      const double w = samples_[i].weight;
      double* block = out_.data() + rows_.offset(s.first);
      double sq[3][kOrders][kMaxN];
      for (int axis = 0; axis < 3; ++axis)
        for (int o = 0; o < kOrders; ++o)
          for (int j = 0; j < n_; ++j) sq[axis][o][j] = s.b[axis][o][j] * s.b[axis][o][j];
      for (int k = 0; k < n_; ++k) {
        double tz[kOrders][kOrders] = {};  // [a][b]: sum over c of weight z_c(k)^2
        for (int a = 0; a < kOrders; ++a)
          for (int b = 0; b < kOrders; ++b)
            for (int c = 0; c < kOrders; ++c) tz[a][b] += weight[a][b][c] * sq[2][c][k];
        for (int j = 0; j < n_; ++j) {
          double ty[kOrders] = {};  // [a]: and over b of y_b(j)^2
          for (int a = 0; a < kOrders; ++a)
            for (int b = 0; b < kOrders; ++b) ty[a] += tz[a][b] * sq[1][b][j];
          double* row = block + j * rows_.y_stride + k * rows_.z_stride;
          for (int q = 0; q < n_; ++q) {
            double sum = 0;
            for (int a = 0; a < kOrders; ++a) sum += ty[a] * sq[0][a][q];
            row[q] += w * sum;
          }
        }
      }
    });
    std::vector<double> d(free_.size());
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = anchor_ + out_[free_[i]];
    return d;
  }

  // |f| / |grad f| at each sample for the field of `values`.
  void offsets(const std::vector<double>& values, double lost_distance,
               SplineFitReport& report) const {
    std::vector<double> off(samples_.size());
    tbb::parallel_for(std::size_t(0), samples_.size(), [&](std::size_t i) {
      Derivatives d;
      fit_kernel::contract(values.data(), rows_, basis_[i], n_, d);
      const double g =
          std::sqrt(d[1][0][0] * d[1][0][0] + d[0][1][0] * d[0][1][0] + d[0][0][1] * d[0][0][1]);
      off[i] = std::abs(d[0][0][0]) / std::max(g, 1e-300);
    });
    double sum = 0, weight = 0, lost = 0;
    report.max_offset = 0;
    for (std::size_t i = 0; i < off.size(); ++i) {
      sum += samples_[i].weight * off[i] * off[i];
      weight += samples_[i].weight;
      report.max_offset = std::max(report.max_offset, off[i]);
      if (!(off[i] <= lost_distance)) lost += samples_[i].weight;
    }
    report.rms_offset = weight > 0 ? std::sqrt(sum / weight) : 0.0;
    report.lost_share = weight > 0 ? lost / weight : 0.0;
  }

  const std::vector<std::size_t>& free_indices() const { return free_; }

 private:
  int column_of(const Index3& first) const { return first[2] / n_ * columns_y_ + first[1] / n_; }

  // Runs add(sample) for every sample, adding into shared arrays without locks and in the same
  // order every time (results do not depend on the threads): a sample's block spans at most 2
  // columns along y and along z, so columns of one of the four (y, z) parities touch disjoint
  // coefficients and run in parallel, each in sample order.
  template <typename Add>
  void scatter(const Add& add) const {
    const int columns = static_cast<int>(column_start_.size()) - 1;
    const int columns_z = columns / columns_y_;
    for (int parity = 0; parity < 4; ++parity) {
      const int py = parity & 1, pz = parity >> 1;
      const int ny = (columns_y_ - py + 1) / 2, nz = (columns_z - pz + 1) / 2;
      tbb::parallel_for(0, ny * nz, [&](int task) {
        control_.check();
        const int c = (2 * (task / ny) + pz) * columns_y_ + 2 * (task % ny) + py;
        for (std::size_t k = column_start_[c]; k < column_start_[c + 1]; ++k) add(k);
      });
    }
  }

  // out_ = sum over samples of A_s^T W_s (A_s c - targets), c the whole-grid `values`.
  void accumulate(const double* values, bool targets) const {
    for (const std::size_t i : touched_) out_[i] = 0;  // nothing else is written
    scatter([&](std::size_t i) {
      const SampleBasis& s = basis_[i];
      const FitSample& sample = samples_[i];
      Derivatives d, g;  // only the entries of order <= 3 are written and read
      fit_kernel::contract(values, rows_, s, n_, d);
      const double w = sample.weight;
      g[0][0][0] = w * d[0][0][0];
      const Vec3 grad{d[1][0][0], d[0][1][0], d[0][0][1]};
      const double along = dot(grad, sample.normal);
      const Vec3 dg = (w * w_unit_ * (along - (targets ? 1.0 : 0.0))) * sample.normal;
      g[1][0][0] = dg.x;
      g[0][1][0] = dg.y;
      g[0][0][1] = dg.z;
      g[2][0][0] = g[0][2][0] = g[0][0][2] = g[1][1][0] = g[1][0][1] = g[0][1][1] = 0;
      for (int a = 0; a <= 3; ++a)
        for (int b = 0; a + b <= 3; ++b) {
          const int cc = 3 - a - b;
          g[a][b][cc] = w * w_third_ * multiplicity(a, b, cc) * d[a][b][cc];
        }
      fit_kernel::expand(g, s, n_, rows_, out_.data());
    });
  }

  const FitGrid& grid_;
  std::vector<FitSample> samples_;  // in basis_'s order
  const RunControl& control_;
  int n_;
  double w_unit_ = 0, w_third_ = 0, anchor_ = 0;
  BlockRows rows_;
  mutable std::vector<double> in_, out_;  // whole-grid images (see apply)
  std::vector<std::size_t> free_;         // the unknowns: free coefficients in some sample's block
  std::vector<std::size_t> touched_;      // every coefficient in some sample's block
  std::vector<KnotVector> knots_;
  std::unique_ptr<SampleBasis[]> basis_;  // in samples_' order
  int columns_y_ = 1;
  std::vector<std::size_t> column_start_;  // first sample of each scatter() column
};

double dot_product(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

// Finer levels start from the next coarser one's solution (nested iteration): Jacobi conjugate
// gradients converge slowly on the penalty's long-range coupling (not within 80 iterations at
// 13 knots per feature; within 80 at 3).
constexpr double kDirectRatio = 4.5;

std::size_t at(const Index3& n, int i, int j, int k) {
  return static_cast<std::size_t>(i) +
         static_cast<std::size_t>(n[0]) *
             (static_cast<std::size_t>(j) +
              static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(k));
}

bool samples_inside(const FitGrid& grid, const std::vector<FitSample>& samples);

SplineFitReport solve_level(FitGrid& grid, const std::vector<FitSample>& samples,
                            const SplineFitOptions& options, const RunControl& control);

}  // namespace

FitGrid coarser_grid(const FitGrid& g) {
  FitGrid c;
  c.degree = g.degree;
  c.spacing = 2 * g.spacing;
  c.origin = g.origin;
  for (int a = 0; a < 3; ++a) c.size[a] = (g.size[a] + 1) / 2;
  c.values.resize(static_cast<std::size_t>(c.size[0]) * c.size[1] * c.size[2]);
  c.free.assign(c.values.size(), 1);
  for (int k = 0; k < c.size[2]; ++k)
    for (int j = 0; j < c.size[1]; ++j)
      for (int i = 0; i < c.size[0]; ++i)
        c.values[at(c.size, i, j, k)] = g.values[at(g.size, 2 * i, 2 * j, 2 * k)];
  return c;
}

void refine_grid(const FitGrid& coarse, FitGrid& fine) {
  const int p = fine.degree, half = (p + 1) / 2;
  double mask[kMaxDegree + 2];
  for (int k = 0; k <= p + 1; ++k) {
    double b = 1;
    for (int i = 1; i <= k; ++i) b = b * (p + 2 - i) / i;
    mask[k] = b / std::ldexp(1.0, p);
  }
  Index3 n = coarse.size;
  std::vector<double> from = coarse.values, to;
  for (int axis = 0; axis < 3; ++axis) {
    Index3 m = n;
    m[axis] = fine.size[axis];
    to.assign(static_cast<std::size_t>(m[0]) * m[1] * m[2], 0.0);
    for (int k = 0; k < m[2]; ++k)
      for (int j = 0; j < m[1]; ++j)
        for (int i = 0; i < m[0]; ++i) {
          const int f = axis == 0 ? i : (axis == 1 ? j : k);
          double sum = 0, weight = 0;
          for (int c = (f - half) / 2 - 1; 2 * c <= f + half; ++c) {
            if (c < 0 || c >= n[axis] || std::abs(f - 2 * c) > half) continue;
            int src[3] = {i, j, k};
            src[axis] = c;
            const double w = mask[f - 2 * c + half];
            sum += w * from[at(n, src[0], src[1], src[2])];
            weight += w;
          }
          to[at(m, i, j, k)] = weight > 0 ? sum / weight : 0.0;
        }
    from.swap(to);
    n = m;
  }
  for (std::size_t i = 0; i < fine.values.size(); ++i)
    if (fine.free[i]) fine.values[i] = from[i];
}

namespace {

bool samples_inside(const FitGrid& grid, const std::vector<FitSample>& samples) {
  const int margin = grid.degree / 2 + 1;
  for (const FitSample& s : samples)
    for (int a = 0; a < 3; ++a) {
      const double u = (s.position[a] - grid.origin[a]) / grid.spacing;
      if (!(u >= margin && u <= grid.size[a] - 1 - margin)) return false;
    }
  return true;
}

}  // namespace

SplineFitReport fit_spline(FitGrid& grid, const std::vector<FitSample>& samples,
                           const SplineFitOptions& options, const RunControl& control) {
  const std::size_t count = static_cast<std::size_t>(grid.size[0]) * grid.size[1] * grid.size[2];
  if (grid.values.size() != count || grid.free.size() != count)
    throw Error("spline fit: the grid's arrays do not match its size");
  if (grid.degree < kMinFieldDegree || grid.degree > kMaxDegree)
    throw Error("spline fit: degree " + std::to_string(grid.degree) + " is out of range");
  if (!(options.feature_scale > 0) || !(grid.spacing > 0) || !(options.anchor > 0))
    throw Error("spline fit: the feature scale, the spacing and the anchor must be positive");
  if (!samples_inside(grid, samples)) throw Error("spline fit: a sample lies outside the fit grid");
  control.report("fitting the field", 0);
  return solve_level(grid, samples, options, control);
}

namespace {

SplineFitReport solve_level(FitGrid& grid, const std::vector<FitSample>& samples,
                            const SplineFitOptions& options, const RunControl& control) {
  int iterations = options.max_iterations;
  if (grid.degree % 2 == 1 && options.feature_scale > kDirectRatio * grid.spacing) {
    FitGrid coarse = coarser_grid(grid);
    if (samples_inside(coarse, samples)) {
      SplineFitOptions start = options;
      start.give_up = nullptr;  // only the finest level's offsets are the fit's
      solve_level(coarse, samples, start, control);
      refine_grid(coarse, grid);
    }
  }
  const FitProblem problem(grid, samples, options, control);
  SplineFitReport report;
  const std::size_t n = problem.unknowns();
  if (samples.empty()) return report;
  if (n == 0) {  // nothing to solve for: the offsets of the field as it is
    problem.offsets(grid.values, options.lost_fraction * options.feature_scale, report);
    return report;
  }

  // Preconditioned conjugate gradients on the change of the free coefficients, from zero.
  std::vector<double> x(n, 0.0), r, z(n), p, q;
  problem.right_hand_side(r);
  const std::vector<double> diagonal = problem.diagonal();
  const double rhs_norm = std::sqrt(dot_product(r, r));
  for (std::size_t i = 0; i < n; ++i) z[i] = r[i] / diagonal[i];
  p = z;
  double rz = dot_product(r, z);
  double residual = rhs_norm;
  for (int it = 0; it < iterations && rhs_norm > 0; ++it) {
    control.check();
    if (residual <= options.tolerance * rhs_norm) break;
    problem.apply(p, q);
    const double alpha = rz / dot_product(p, q);
    // One pass (each sum still in index order, as separate loops would add them).
    double rr = 0, rz_next = 0;
    for (std::size_t i = 0; i < n; ++i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
      rr += r[i] * r[i];
      z[i] = r[i] / diagonal[i];
      rz_next += r[i] * z[i];
    }
    residual = std::sqrt(rr);
    const double beta = rz_next / rz;
    rz = rz_next;
    for (std::size_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
    report.iterations = it + 1;
    control.report("fitting the field", static_cast<double>(report.iterations) / iterations);
    if (options.give_up &&
        std::find(options.give_up_checks.begin(), options.give_up_checks.end(),
                  report.iterations) != options.give_up_checks.end() &&
        residual > options.tolerance * rhs_norm) {
      // The iterate in place, the free start values kept aside to be put back exactly.
      const std::vector<std::size_t>& free = problem.free_indices();
      std::vector<double> start(n);
      for (std::size_t i = 0; i < n; ++i) {
        start[i] = grid.values[free[i]];
        grid.values[free[i]] += x[i];
      }
      SplineFitReport early = report;
      problem.offsets(grid.values, options.lost_fraction * options.feature_scale, early);
      if (options.give_up(early)) {
        early.gave_up = true;
        early.relative_residual = residual / rhs_norm;
        return early;
      }
      for (std::size_t i = 0; i < n; ++i) grid.values[free[i]] = start[i];
    }
  }
  report.relative_residual = rhs_norm > 0 ? residual / rhs_norm : 0.0;
  const std::vector<std::size_t>& free = problem.free_indices();
  for (std::size_t i = 0; i < n; ++i) grid.values[free[i]] += x[i];
  problem.offsets(grid.values, options.lost_fraction * options.feature_scale, report);
  return report;
}

}  // namespace

}  // namespace ridges
