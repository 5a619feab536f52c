// What sampling alone puts into a fitted field, measured: the ellipsoid is meshed `fits` times
// from grids shifted by random fractions of a voxel (and its vertices optionally jittered), each
// mesh fitted as a user's would be, and at points of the exact ellipsoid the spread of k1 - k2,
// of phi_i and of phi_i's slope along t_i (across a ridge of k_i) between the fits is compared
// with what confidence.hpp's model predicts for them. With `knots` set, one mesh is fitted on
// knot grids of different spacing instead (at the first fit's feature scale): the spread is then
// what the knot lattice puts into the field. Shared by bench_confidence_calibration and the test
// of the model.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "ridges/extract/confidence.hpp"
#include "ridges/readers/mesh_source.hpp"
#include "ridges/run/extraction_run.hpp"
#include "ridges/surface/surface_projection.hpp"
#include "support/geometry_support.hpp"
#include "support/meshed_surfaces.hpp"

namespace ridges::test {

struct SpreadSetup {
  double a = 3, b = 2, c = 1;
  int samples = 100;  // grid points along the longest side
  double jitter = 0;  // rms vertex displacement, in grid spacings
  double scale = 0;   // --scale (0: the default)
  int fits = 4;       // meshings compared
  double knots = 0;   // > 0: one meshing, knot spacings feature / 3 times 1 +- knots / 2
  int points = 400;   // on the exact surface
  unsigned seed = 11;
};

// rms over the points: [0] k1 - k2, [1] phi1, [2] phi2, [3] slope of phi1 along t1, [4] of phi2
// along t2. `measured` is the spread between fits (unbiased), `model` the prediction.
struct SpreadFigures {
  std::array<double, 5> measured{}, model{};
  // The slopes of phi1, phi2 over the quarter of the points where k1, resp. k2, is largest (the
  // model grows with it).
  std::array<double, 2> curved_measured{}, curved_model{};
  double feature_scale = 0, noise = 0, spacing = 0;  // spacing: the model's (median edge)
  int points = 0;
};

inline SpreadFigures sampling_spread(const SpreadSetup& s) {
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  const double longest = 2 * std::max({s.a, s.b, s.c});
  const double h = longest / s.samples;
  const auto f = [&](Vec3 p) {
    return p.x * p.x / (s.a * s.a) + p.y * p.y / (s.b * s.b) + p.z * p.z / (s.c * s.c) - 1;
  };
  std::vector<LoadedSource> fits;
  TriangleMesh mesh;
  SourceSpec spec;
  spec.scale = s.scale;
  for (int r = 0; r < s.fits; ++r) {
    if (r == 0 || s.knots <= 0) {
      const Vec3 lo{-s.a - (2 + u(rng)) * h, -s.b - (2 + u(rng)) * h, -s.c - (2 + u(rng)) * h};
      mesh = mesh_implicit(f, lo, -1.0 * lo + Vec3{h, h, h}, h);
      // Isotropic, jitter h in all: its normal part, what the noise measure sees, is a third.
      for (float& x : mesh.xyz) x += static_cast<float>(s.jitter * h / std::sqrt(3.0) * g(rng));
    }
    if (s.knots > 0) {
      if (r == 0) spec.scale = mesh_to_surface(mesh, spec).feature_scale;
      const double spread = s.knots * (static_cast<double>(r) / (s.fits - 1) - 0.5);
      spec.resolution = static_cast<int>(std::lround(longest / (spec.scale / 3) * (1 + spread)));
    }
    fits.push_back(mesh_to_surface(mesh, spec));
  }
  // What extraction would take from the first fit.
  const ConfidenceModel model = confidence_model(options_for_source({}, fits[0]));
  char text[160];
  std::snprintf(text, sizeof text, "x^2/%.17g+y^2/%.17g+z^2/%.17g-1", s.a * s.a, s.b * s.b,
                s.c * s.c);
  const double m = 0.6 * longest;
  const Surface exact = polynomial_surface(text, Box{{-m, -m, -m}, {m, m, m}});
  const double step = model.feature_scale / 10;
  // The jet of a fit at world point q, and its phi_w signed along the exact direction `along`.
  const auto jet_at = [](const LoadedSource& fit, Vec3 q) {
    const Vec3 local = fit.world_from_field.apply_inverse(q);
    return monge_jet_at(fit.surface, project_to_surface(fit.surface, local));
  };
  const auto signed_phi = [](const LoadedSource& fit, const MongeJet& j, int w, Vec3 along) {
    const double sign = dot(fit.world_from_field.rotate(w == 1 ? j.t1 : j.t2), along) < 0 ? -1 : 1;
    return sign * (w == 1 ? j.phi1 : j.phi2);
  };
  SpreadFigures out;
  std::array<double, 5> sum{};
  // Per point and slope: k_i, the spread's variance, the model's square.
  std::array<std::vector<std::array<double, 3>>, 2> slopes;
  while (out.points < s.points) {
    const Vec3 d = random_unit(rng);
    Vec3 p{s.a * d.x, s.b * d.y, s.c * d.z};
    p = (1 / std::sqrt(f(p) + 1)) * p;
    const MongeJet e = monge_jet_at(exact, p);
    if (e.k1 - e.k2 < 0.05 * e.k1) continue;  // directions are undefined near the umbilics
    std::vector<std::array<double, 5>> v(fits.size());
    for (std::size_t r = 0; r < fits.size(); ++r) {
      const LoadedSource& fit = fits[r];
      const MongeJet j = jet_at(fit, p);
      v[r][0] = j.k1 - j.k2;
      v[r][1] = signed_phi(fit, j, 1, e.t1);
      v[r][2] = signed_phi(fit, j, 2, e.t2);
      for (int w = 1; w <= 2; ++w) {
        const Vec3 t = w == 1 ? e.t1 : e.t2;
        const double ahead = signed_phi(fit, jet_at(fit, p + step * t), w, t);
        const double behind = signed_phi(fit, jet_at(fit, p - step * t), w, t);
        v[r][2 + w] = (ahead - behind) / (2 * step);
      }
    }
    for (int q = 0; q < 5; ++q) {
      double mean = 0, var = 0;
      for (const auto& x : v) mean += x[q] / v.size();
      for (const auto& x : v) var += (x[q] - mean) * (x[q] - mean) / (v.size() - 1);
      sum[q] += var;
      if (q >= 3) {
        const double k = q == 3 ? e.k1 : e.k2, noise = model.phi_slope_noise(k);
        slopes[q - 3].push_back({k, var, noise * noise});
      }
    }
    ++out.points;
  }
  for (int q = 0; q < 5; ++q) out.measured[q] = std::sqrt(sum[q] / out.points);
  const double sigma = model.third_derivative_noise();
  out.model = {model.curvature_noise(), sigma, sigma, 0, 0};
  for (int w = 0; w < 2; ++w) {
    std::vector<std::array<double, 3>>& v = slopes[w];
    std::sort(v.begin(), v.end());
    double all = 0, curved = 0, curved_model = 0, n = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      all += v[i][2];
      if (4 * i < 3 * v.size()) continue;
      curved += v[i][1];
      curved_model += v[i][2];
      ++n;
    }
    out.model[3 + w] = std::sqrt(all / static_cast<double>(v.size()));
    out.curved_measured[w] = std::sqrt(curved / n);
    out.curved_model[w] = std::sqrt(curved_model / n);
  }
  out.feature_scale = model.feature_scale;
  out.noise = model.noise;
  out.spacing = model.spacing;
  return out;
}

}  // namespace ridges::test
