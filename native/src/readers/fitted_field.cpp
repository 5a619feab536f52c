#include "fitted_field.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "memory_guard.hpp"
#include "mesh_grids.hpp"
#include "ridges/error.hpp"
#include "ridges/field/coefficient_source.hpp"
#include "ridges/field/dense_grid.hpp"

namespace ridges {

namespace {

// Outside +1, inside -1 (winding number level + 1/2), and in between across the level where
// the winding number closes a hole: there it varies smoothly, and with it the field's start
// values.
double side(double winding, double level) {
  return std::clamp(4 * (level - winding), -1.0, 1.0);
}

// Node (i, j, k) of a grid of `size` nodes stored x fastest.
std::size_t node_index(const Index3& size, int i, int j, int k) {
  return static_cast<std::size_t>(i) +
         static_cast<std::size_t>(size[0]) *
             (static_cast<std::size_t>(j) +
              static_cast<std::size_t>(size[1]) * static_cast<std::size_t>(k));
}

// The node values interpolated trilinearly at `u` (in node units; clamped to the nodes).
double trilinear(const std::vector<double>& values, const Index3& size, Vec3 u) {
  int node[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    node[a] = std::clamp(static_cast<int>(std::floor(u[a])), 0, size[a] - 2);
    t[a] = std::clamp(u[a] - node[a], 0.0, 1.0);
  }
  double sum = 0;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = c >> 2;
    sum += (dx ? t[0] : 1 - t[0]) * (dy ? t[1] : 1 - t[1]) * (dz ? t[2] : 1 - t[2]) *
           values[node_index(size, node[0] + dx, node[1] + dy, node[2] + dz)];
  }
  return sum;
}

// Signs the unsigned distances of `grid` by the winding number: exactly on the narrow band (the
// free coefficients, where it jumps across the mesh), interpolated from every kStride-th
// coefficient elsewhere. That is safe: a coefficient off the band lies farther from the mesh
// than the band's half width (degree + 3 knots), more than the diagonal of a coarse cell (about
// 7 knots), so the cell's corners lie on its side of the mesh, where the number is smooth.
void sign_by_winding(const WindingSign& winding, FitGrid& grid, const RunControl& control) {
  constexpr int kStride = 4;
  Index3 coarse;
  for (int a = 0; a < 3; ++a) coarse[a] = (grid.size[a] - 1) / kStride + 2;
  const auto position = [&](double i, double j, double k) {
    return grid.origin + grid.spacing * Vec3{i, j, k};
  };
  std::vector<double> w(static_cast<std::size_t>(coarse[0]) * coarse[1] * coarse[2]);
  tbb::parallel_for(0, coarse[2], [&](int k) {
    control.check();
    for (int j = 0; j < coarse[1]; ++j)
      for (int i = 0; i < coarse[0]; ++i)
        w[node_index(coarse, i, j, k)] =
            winding.number->at(position(kStride * i, kStride * j, kStride * k));
  });
  tbb::parallel_for(0, grid.size[2], [&](int k) {
    control.check();
    for (int j = 0; j < grid.size[1]; ++j)
      for (int i = 0; i < grid.size[0]; ++i) {
        const std::size_t at = node_index(grid.size, i, j, k);
        const double number =
            grid.free[at]
                ? winding.number->at(position(i, j, k))
                : trilinear(w, coarse, (1.0 / kStride) * Vec3{double(i), double(j), double(k)});
        grid.values[at] = std::abs(grid.values[at]) * side(number, winding.level);
      }
  });
}

// The start values (the coefficients as they are before the fit) interpolated trilinearly
// between their nodes: the distance field the samples' normals are checked against.
double start_value(const FitGrid& grid, Vec3 p) {
  return trilinear(grid.values, grid.size, (1 / grid.spacing) * (p - grid.origin));
}

}  // namespace

FittedField fit_level_set(const openvdb::FloatGrid& level_set, std::vector<FitSample> samples,
                          double feature_scale, int degree, const RunControl& control,
                          WindingSign winding,
                          std::function<bool(const SplineFitReport&)> give_up) {
  const double h = level_set.voxelSize()[0];
  const openvdb::CoordBBox active = level_set.evalActiveVoxelBoundingBox();
  if (active.empty()) throw Error("the distance field is empty");
  // The same padding and layout as a VDB source, so the knots are those of vdb_grid_source.
  const int pad = degree + 2;
  const openvdb::Coord offset = active.min() - openvdb::Coord(pad);
  const openvdb::Coord dim = active.dim() + openvdb::Coord(2 * pad);
  FitGrid grid;
  grid.size = {dim.x(), dim.y(), dim.z()};
  grid.spacing = h;
  grid.origin = {h * offset.x(), h * offset.y(), h * offset.z()};
  grid.degree = degree;
  const double count = static_cast<double>(dim.x()) * dim.y() * dim.z();
  // Per coefficient: value, free flag and the solver's two whole-grid images (25 bytes), and its
  // six vectors on the free ones (about a third of the box here); per sample: two copies (56
  // bytes each), its basis values (about 1 KB, written once, spline_fit.cpp) and its order.
  check_memory(count * 41.0 + samples.size() * 1300.0, "fitting the field to the samples",
               "use a larger --scale or a lower --resolution");
  grid.values.resize(static_cast<std::size_t>(count));
  grid.free.resize(grid.values.size());
  tbb::parallel_for(0, dim.z(), [&](int k) {
    control.check();
    openvdb::FloatGrid::ConstAccessor acc = level_set.getConstAccessor();
    for (int j = 0; j < dim.y(); ++j)
      for (int i = 0; i < dim.x(); ++i) {
        const openvdb::Coord c = offset + openvdb::Coord(i, j, k);
        const std::size_t at = node_index(grid.size, i, j, k);
        float v = 0;
        grid.free[at] = acc.probeValue(c, v) ? 1 : 0;
        grid.values[at] = v;
      }
  });
  control.check();
  if (winding.number) sign_by_winding(winding, grid, control);

  // Normals up the start values' gradient (signed distances, signed by the winding number for
  // open meshes): a mesh's triangles may be wound inward or mixed.
  tbb::parallel_for(std::size_t(0), samples.size(), [&](std::size_t i) {
    FitSample& s = samples[i];
    const Vec3 a = s.position + 0.5 * h * s.normal, b = s.position - 0.5 * h * s.normal;
    if (start_value(grid, a) < start_value(grid, b)) s.normal = -s.normal;
  });

  SplineFitOptions options;
  options.feature_scale = feature_scale;
  options.give_up = std::move(give_up);
  options.give_up_checks = {kFirstCheck, kEarlyCheck, kLateCheck};
  FittedField out;
  out.samples = samples.size();
  out.report = fit_spline(grid, samples, options, control);
  // A dense store: surface_cells bounds all its blocks in one pass (dense_values()), so the
  // fit's band is not needed once the fit is done.
  auto coefficients = std::make_shared<DenseCoefficients>(grid.size, std::move(grid.values));
  out.field = std::make_shared<BSplineField>(
      make_uniform_field(coefficients, {h, h, h}, grid.origin, degree));
  return out;
}

FittedField fit_halving(
    MeshScales& scales, const MeshScales& finest, const SourceSpec& spec, double size, double noise,
    const RunControl& control,
    const std::function<FittedField(const MeshScales&, const RunControl&,
                                    std::function<bool(const SplineFitReport&)>)>& fit_at) {
  const double detail_limit = kDetailRatio * std::max(noise, 1e-300);
  const auto strays = [detail_limit](const SplineFitReport& r, double lost_margin = 1,
                                     double detail_margin = 1) {
    return r.lost_share > lost_margin * kLostShare || r.rms_offset > detail_margin * detail_limit;
  };
  const auto holds = [&](const FittedField& f) { return !(f.report.gave_up || strays(f.report)); };
  const auto may_halve = [&](const MeshScales& s) {
    return spec.scale <= 0 && spec.resolution <= 0 && finest.feature < s.feature;
  };
  const auto give_up = [&](const MeshScales& s) -> std::function<bool(const SplineFitReport&)> {
    if (!may_halve(s)) return {};
    return [strays, detail_limit](const SplineFitReport& r) {
      if (r.iterations < kEarlyCheck) return r.rms_offset > kFirstDetailMargin * detail_limit;
      return r.iterations < kLateCheck ? strays(r, kEarlyLostMargin, kEarlyDetailMargin)
                                       : strays(r, kLateLostMargin, kLateDetailMargin);
    };
  };
  // The fits that decide the scale have three knots per feature; the accepted one is done again
  // with five where its scale allows (knot_spacing, kFineKnotSpacings). Five knots cost a fit
  // given up a nested coarse level: deciding with them made the same choices on every input
  // measured, at 9-27 % more time (camel, fandisk, moai, bunny: their first fits span 15 edges).
  const auto final_voxel = [&](const MeshScales& s) {
    return spec.resolution > 0 ? s.voxel : knot_spacing(s.feature, size, s.spacing);
  };
  if (!may_halve(scales)) scales.voxel = final_voxel(scales);  // the only fit: final knots now
  FittedField fit = fit_at(scales, control.part(0, 0.5), give_up(scales));
  double part = 0.5;
  if (scales.wider > scales.feature && may_halve(scales) && holds(fit)) {
    // The clamp cut the noise's scale and the fit holds there: the noise's scale, if it holds
    // (MeshScales::wider). Not where three edges span more than the clamp (Blender's primitives):
    // there the subdivided cube showed 3 of its 24 min ridges from corner to face (confidence
    // 0.61, the others 0.34-0.36) beside its 12 crests.
    MeshScales wider = scales;
    wider.feature = scales.wider;
    wider.voxel = knot_spacing(wider.feature, size);
    FittedField f = fit_at(wider, control.part(part, 0.75), give_up(wider));
    part = 0.75;
    if (holds(f)) {
      fit = std::move(f);
      scales = wider;
    }
  }
  while (may_halve(scales) && !holds(fit)) {
    // Half the scale each time, a quarter when it is far too smooth, down to a few spacings
    // (each fit costs about 4x the last).
    const bool far = fit.report.rms_offset > kQuarterRatio * detail_limit;
    scales.feature = std::max((far ? 0.25 : 0.5) * scales.feature, finest.feature);
    scales.voxel = knot_spacing(scales.feature, size);
    if (!may_halve(scales)) scales.voxel = final_voxel(scales);
    const double next = part + 0.5 * (1 - part);
    fit = fit_at(scales, control.part(part, next), give_up(scales));
    part = next;
  }
  if (const double voxel = final_voxel(scales); voxel < scales.voxel) {
    scales.voxel = voxel;
    fit = fit_at(scales, control.part(part, 1), {});
  }
  return fit;
}

std::string notice_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

LoadedSource fitted_source(const FittedField& fit, const SourceSpec& spec, SourceKind kind,
                           double feature_scale, double noise, const std::string& lost,
                           const std::string& remedy) {
  LoadedSource out;
  out.surface.field = fit.field;
  out.surface.iso = spec.iso.value_or(0.0);
  out.surface.interior = spec.interior.value_or(source_defaults(kind).interior);
  out.kind = kind == SourceKind::Mesh ? "mesh" : "points";
  out.flat_curvature = source_defaults(kind).flat_curvature;
  out.feature_scale = feature_scale;
  out.noise = noise;
  if (fit.report.lost_share > kLostShare)
    out.notices.push_back(notice_number(100 * fit.report.lost_share) + " % of " + lost +
                          " more than " +
                          notice_number(SplineFitOptions{}.lost_fraction * feature_scale) +
                          " from the field: parts thinner than about the feature scale " +
                          notice_number(feature_scale) + " are lost (" + remedy + ")");
  return out;
}

}  // namespace ridges
