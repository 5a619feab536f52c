#include "ridges/readers/volume_noise.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "ridges/error.hpp"
#include "ridges/field/knot_vector.hpp"

namespace ridges {

namespace {

// The residual projector of the least-squares quadratic on a 3x3x3 block: R = I - Q Q^T with
// Q an orthonormal basis of the 10 quadratic monomials (Gram-Schmidt, twice for accuracy).
struct QuadraticResidual {
  double r[27][27];
  QuadraticResidual() {
    double q[10][27];
    for (int n = 0; n < 27; ++n) {
      const double x = n % 3 - 1, y = n / 3 % 3 - 1, z = n / 9 - 1;
      const double m[10] = {1, x, y, z, x * x, y * y, z * z, x * y, y * z, x * z};
      for (int k = 0; k < 10; ++k) q[k][n] = m[k];
    }
    for (int k = 0; k < 10; ++k)
      for (int pass = 0; pass < 2; ++pass) {
        for (int j = 0; j < k; ++j) {
          double d = 0;
          for (int n = 0; n < 27; ++n) d += q[k][n] * q[j][n];
          for (int n = 0; n < 27; ++n) q[k][n] -= d * q[j][n];
        }
        double l = 0;
        for (int n = 0; n < 27; ++n) l += q[k][n] * q[k][n];
        for (int n = 0; n < 27; ++n) q[k][n] /= std::sqrt(l);
      }
    for (int a = 0; a < 27; ++a)
      for (int b = 0; b < 27; ++b) {
        double s = a == b ? 1.0 : 0.0;
        for (int k = 0; k < 10; ++k) s -= q[k][a] * q[k][b];
        r[a][b] = s;
      }
  }
};

std::size_t at(const Index3& n, int i, int j, int k) {
  return static_cast<std::size_t>(i) +
         static_cast<std::size_t>(n[0]) *
             (static_cast<std::size_t>(j) + static_cast<std::size_t>(n[1]) * k);
}

// Voxels whose 3x3x3 block straddles iso, at most about kMaxVoxels of them (a fixed stride).
constexpr std::size_t kMaxVoxels = 200000;

std::vector<Index3> surface_voxels(const DenseGrid& g, double iso) {
  const Index3 n = g.size;
  std::vector<std::vector<Index3>> per_slice(std::max(0, n[2] - 2));
  tbb::parallel_for(1, n[2] - 1, [&](int k) {
    for (int j = 1; j < n[1] - 1; ++j)
      for (int i = 1; i < n[0] - 1; ++i) {
        bool below = false, above = false;
        for (int dk = -1; dk <= 1; ++dk)
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
              const double v = g.values[at(n, i + di, j + dj, k + dk)];
              below |= v < iso;
              above |= v >= iso;
            }
        if (below && above) per_slice[k - 1].push_back({i, j, k});
      }
  });
  std::vector<Index3> all;
  for (const auto& s : per_slice) all.insert(all.end(), s.begin(), s.end());
  if (all.size() > kMaxVoxels) {
    const std::size_t stride = (all.size() + kMaxVoxels - 1) / kMaxVoxels;
    std::vector<Index3> kept;
    for (std::size_t i = 0; i < all.size(); i += stride) kept.push_back(all[i]);
    all.swap(kept);
  }
  return all;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The normalised discrete Gaussian of standard deviation `sigma` voxels, truncated at 3 sigma
// (the single tap 1 for sigma 0).
std::vector<double> gaussian_taps(double sigma) {
  const int r = sigma > 0 ? static_cast<int>(std::ceil(3 * sigma)) : 0;
  std::vector<double> w(2 * r + 1);
  double sum = 0;
  for (int i = -r; i <= r; ++i) sum += w[i + r] = r ? std::exp(-0.5 * i * i / (sigma * sigma)) : 1;
  for (double& v : w) v /= sum;
  return w;
}

// Mean over positions in an interior cell of sum_m c_m^2, c_m = sum_i N_i^(d)(x) w_(i-m), for a
// uniform B-spline of unit knot spacing over voxels blurred by w: how much of one voxel's white
// noise reaches the field's d-th derivative.
double kernel_gain(int degree, int d, double blur) {
  const std::vector<double> w = gaussian_taps(blur);
  const int r = static_cast<int>(w.size() / 2);
  const int count = 4 * (degree + 1) + 2 * r;
  const KnotVector kv = KnotVector::uniform(degree, count, 0, count - degree);
  const int cell = kv.num_cells() / 2;
  const int first = kv.cell_span(cell) - degree;
  double tmp[(KnotVector::kMaxDerivative + 1) * (kMaxDegree + 1)];
  double sum = 0;
  const int positions = 16;
  std::vector<double> c(count + 2 * r + 2);
  for (int s = 0; s < positions; ++s) {
    const double u = kv.knots()[kv.cell_span(cell)] + (s + 0.5) / positions;
    kv.basis_derivatives(cell, u, d, tmp);
    std::fill(c.begin(), c.end(), 0.0);
    for (int i = 0; i <= degree; ++i)
      for (int k = -r; k <= r; ++k) c[first + i + k + r] += tmp[d * (degree + 1) + i] * w[k + r];
    for (double v : c) sum += v * v;
  }
  return sum / positions;
}

// voxel_noise over the given surface voxels.
double noise_at(const DenseGrid& grid, const std::vector<Index3>& voxels) {
  if (voxels.empty()) return 0;
  static const QuadraticResidual R;
  std::vector<double> variance(voxels.size());
  tbb::parallel_for(std::size_t(0), voxels.size(), [&](std::size_t v) {
    const Index3 c = voxels[v];
    double block[27];
    for (int n = 0; n < 27; ++n)
      block[n] =
          grid.values[at(grid.size, c[0] + n % 3 - 1, c[1] + n / 3 % 3 - 1, c[2] + n / 9 - 1)];
    double rss = 0;
    for (int a = 0; a < 27; ++a) {
      double s = 0;
      for (int b = 0; b < 27; ++b) s += R.r[a][b] * block[b];
      rss += block[a] * s;
    }
    variance[v] = std::max(rss, 0.0) / 17;
  });
  // The median of chi^2_17 / 17 is about (1 - 2 / (9 * 17))^3.
  const double chi_median = std::pow(1 - 2.0 / (9 * 17), 3);
  return std::sqrt(median(variance) / chi_median);
}

}  // namespace

DenseGrid block_means(const DenseGrid& g, const Index3& block) {
  DenseGrid out;
  for (int a = 0; a < 3; ++a) out.size[a] = g.size[a] / block[a];
  out.spacing = {g.spacing.x * block[0], g.spacing.y * block[1], g.spacing.z * block[2]};
  for (int a = 0; a < 3; ++a) out.origin[a] = g.origin[a] + 0.5 * (block[a] - 1) * g.spacing[a];
  out.values.assign(
      static_cast<std::size_t>(out.size[0]) * out.size[1] * static_cast<std::size_t>(out.size[2]),
      0.0);
  const double share = 1.0 / (static_cast<double>(block[0]) * block[1] * block[2]);
  tbb::parallel_for(0, out.size[2], [&](int k) {
    for (int dk = 0; dk < block[2]; ++dk)
      for (int j = 0; j < out.size[1] * block[1]; ++j)
        for (int i = 0; i < out.size[0] * block[0]; ++i)
          out.values[at(out.size, i / block[0], j / block[1], k)] +=
              share * g.values[at(g.size, i, j, k * block[2] + dk)];
  });
  return out;
}

double voxel_noise(const DenseGrid& grid, double iso) {
  for (int a = 0; a < 3; ++a)
    if (grid.size[a] < 3) return 0;
  return noise_at(grid, surface_voxels(grid, iso));
}

Vec3 noise_block_width(int degree, const Vec3& blur) {
  // 1 where there is no blur, growing from there without a jump.
  const double spline = (degree + 1) / 12.0;
  Vec3 out;
  for (int a = 0; a < 3; ++a)
    out[a] = 1 + kNoiseBlockWidth * (std::sqrt(spline + blur[a] * blur[a]) - std::sqrt(spline));
  return out;
}

VoxelNoiseSample sample_voxel_noise(const DenseGrid& grid, double iso, Vec3 width) {
  VoxelNoiseSample out;
  out.spacing = grid.spacing;
  for (int a = 0; a < 3; ++a)
    if (grid.size[a] < 3) return out;
  const std::vector<Index3> voxels = surface_voxels(grid, iso);
  out.voxel_sigma = out.measured_sigma = noise_at(grid, voxels);
  // The white noise per voxel that leaves as much over block means of `block` voxels; 0 where
  // no block's 3x3x3 neighbourhood straddles the isosurface.
  auto white_over = [&](const Index3& block) {
    if (block[0] * block[1] * block[2] == 1) return out.measured_sigma;
    const DenseGrid means = block_means(grid, block);
    return noise_at(means, surface_voxels(means, iso)) *
           std::sqrt(static_cast<double>(block[0]) * block[1] * block[2]);
  };
  // Whole blocks just under and over the width (at most a third of the grid, so that 3 means
  // remain), interpolated in the logarithms of the noise and of the block's volume: a width of
  // 2.3 voxels is neither 2 nor 3, and rounding would make the confidence jump between nearby
  // scales, and between a scan and its block average.
  Index3 lo, hi;
  double volume = 1, lo_volume = 1, hi_volume = 1;
  for (int a = 0; a < 3; ++a) {
    width[a] = std::clamp(width[a], 1.0, std::floor(grid.size[a] / 3.0));
    lo[a] = static_cast<int>(std::floor(width[a]));
    hi[a] = static_cast<int>(std::ceil(width[a]));
    volume *= width[a];
    lo_volume *= lo[a];
    hi_volume *= hi[a];
  }
  if (hi_volume > 1 && out.measured_sigma > 0) {
    const double at_lo = white_over(lo), at_hi = lo == hi ? at_lo : white_over(hi);
    const double t = at_hi > 0 && hi_volume > lo_volume
                         ? std::log(volume / lo_volume) / std::log(hi_volume / lo_volume)
                         : 0;
    const double white =
        at_lo > 0 ? std::exp((1 - t) * std::log(at_lo) + t * std::log(at_hi > 0 ? at_hi : at_lo))
                  : 0;
    // Above the sampling scatter of white noise's two measures (a few per cent).
    if (white > kCorrelatedMargin * out.measured_sigma) {
      out.block_width = width;
      out.block_white = out.voxel_sigma = white;
    }
  }
  const std::size_t stride = std::max<std::size_t>(1, voxels.size() / 4000);
  for (std::size_t v = 0; v < voxels.size(); v += stride) {
    const Index3 c = voxels[v];
    out.points.push_back({grid.origin.x + c[0] * grid.spacing.x,
                          grid.origin.y + c[1] * grid.spacing.y,
                          grid.origin.z + c[2] * grid.spacing.z});
  }
  return out;
}

VolumeNoise volume_noise(const DenseGrid& raw, const BSplineField& field, double iso, int degree,
                         const Vec3& blur) {
  return volume_noise(sample_voxel_noise(raw, iso, noise_block_width(degree, blur)), field, iso,
                      degree, blur);
}

VolumeNoise volume_noise(const VoxelNoiseSample& raw, const BSplineField& field, double iso,
                         int degree, const Vec3& blur) {
  VolumeNoise out;
  out.voxel_sigma = raw.voxel_sigma;
  out.measured_sigma = raw.measured_sigma;
  out.block_width = raw.block_width;
  out.block_white = raw.block_white;
  if (!(out.voxel_sigma > 0)) return out;
  // |grad f| at voxel centres next to the isosurface (within half a voxel of it, to first order).
  std::vector<double> gradients;
  const Box domain = field.domain();
  const double finest = std::min({raw.spacing.x, raw.spacing.y, raw.spacing.z});
  for (const Vec3& p : raw.points) {
    bool inside = true;
    for (int a = 0; a < 3; ++a) inside &= p[a] >= domain.lo[a] && p[a] <= domain.hi[a];
    if (!inside) continue;
    const FieldJet jet = field.evaluate(p, 1);
    const double g = norm(jet.gradient());
    if (g > 0 && std::abs(jet.value() - iso) < 0.5 * g * finest) gradients.push_back(g);
  }
  out.gradient = median(gradients);
  if (!(out.gradient > 0)) return out;
  // Noise of d-th derivatives along each axis (spacing honoured), the mean over the axes.
  double gain[3][5];
  for (int a = 0; a < 3; ++a)
    for (int d : {0, 2, 3, 4}) gain[a][d] = kernel_gain(degree, d, blur[a]);
  double var2 = 0, var3 = 0, var4 = 0;
  for (int a = 0; a < 3; ++a) {
    const double h = raw.spacing[a];
    const double across = gain[(a + 1) % 3][0] * gain[(a + 2) % 3][0];
    var2 += gain[a][2] * across / std::pow(h, 4) / 3;
    var3 += gain[a][3] * across / std::pow(h, 6) / 3;
    var4 += gain[a][4] * across / std::pow(h, 8) / 3;
  }
  out.slope_sigma = out.voxel_sigma * std::sqrt(var4) / out.gradient;
  out.curvature_sigma = out.voxel_sigma * std::sqrt(var2) / out.gradient;
  out.third_sigma = out.voxel_sigma * std::sqrt(var3) / out.gradient;
  out.feature_scale = 2 * std::numbers::pi * out.curvature_sigma / out.third_sigma;
  out.noise = 2 * out.curvature_sigma * std::pow(out.feature_scale / (2 * std::numbers::pi), 2);
  return out;
}

void weigh_by_noise(LoadedSource& source, const VolumeNoise& noise) {
  if (!(noise.noise > 0)) return;
  source.noise = 2 * noise.noise;
  source.feature_scale = noise.feature_scale;
  source.slope_noise = 2 * noise.slope_sigma;
  char text[320];
  const bool correlated = noise.voxel_sigma > noise.measured_sigma;
  std::snprintf(text, sizeof text,
                "the voxels' noise is %.3g (rms, near the isosurface, where |grad| is %.3g)%s",
                noise.measured_sigma, noise.gradient,
                correlated ? "" : ": ridges are weighed against it");
  source.notices.push_back(text);
  if (correlated) {
    std::snprintf(text, sizeof text,
                  "the noise is correlated: over block means of %.2g x %.2g x %.2g voxels, the "
                  "smoothing's width, it is that of white noise of %.3g per voxel; ridges at "
                  "this feature scale are weighed against that",
                  noise.block_width.x, noise.block_width.y, noise.block_width.z, noise.voxel_sigma);
    source.notices.push_back(text);
  }
}

Vec3 scale_blur(const Vec3& spacing, double feature_scale, int degree) {
  Vec3 out{0, 0, 0};
  const double total = feature_scale / (2 * std::numbers::pi);
  const double spline = std::sqrt((degree + 1) / 12.0);
  for (int a = 0; a < 3; ++a) {
    const double s = total / spacing[a];
    out[a] = s > spline ? std::sqrt(s * s - spline * spline) : 0.0;
  }
  return out;
}

void blur_grid(DenseGrid& grid, const Vec3& blur) {
  const Index3 n = grid.size;
  for (int axis = 0; axis < 3; ++axis) {
    if (!(blur[axis] > 0)) continue;
    const std::vector<double> w = gaussian_taps(blur[axis]);
    const int r = static_cast<int>(w.size() / 2);
    if (r >= n[axis])
      throw Error("the feature scale is wider than the volume along axis " + std::to_string(axis) +
                  ": use a smaller --scale");
    const int u = axis == 0 ? 1 : 0, v = axis == 2 ? 1 : 2;
    tbb::parallel_for(0, n[u] * n[v], [&](int line) {
      int idx[3];
      idx[u] = line % n[u];
      idx[v] = line / n[u];
      std::vector<double> in(n[axis]);
      for (int f = 0; f < n[axis]; ++f) {
        idx[axis] = f;
        in[f] = grid.values[at(n, idx[0], idx[1], idx[2])];
      }
      for (int f = 0; f < n[axis]; ++f) {
        double sum = 0;
        for (int k = -r; k <= r; ++k) sum += w[k + r] * in[std::clamp(f + k, 0, n[axis] - 1)];
        idx[axis] = f;
        grid.values[at(n, idx[0], idx[1], idx[2])] = sum;
      }
    });
  }
}

}  // namespace ridges
