#include "fitted_field.hpp"

#include <openvdb/tools/Interpolation.h>
#include <tbb/parallel_for.h>

#include <cstdio>

#include "memory_guard.hpp"
#include "mesh_grids.hpp"
#include "ridges/error.hpp"
#include "ridges/field/coefficient_source.hpp"
#include "ridges/field/dense_grid.hpp"

namespace ridges {

FittedField fit_level_set(const openvdb::FloatGrid& level_set, std::vector<FitSample> samples,
                          double feature_scale, int degree, const RunControl& control) {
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
  // six vectors on the free ones (about a third of the box here); per sample: a copy and its
  // basis values (spline_fit.cpp).
  check_memory(count * 41.0 + samples.size() * 1200.0, "mesh: fitting the field",
               "use a larger --scale or a lower --resolution");
  grid.values.resize(static_cast<std::size_t>(count));
  grid.free.resize(grid.values.size());
  tbb::parallel_for(0, dim.z(), [&](int k) {
    control.check();
    openvdb::FloatGrid::ConstAccessor acc = level_set.getConstAccessor();
    for (int j = 0; j < dim.y(); ++j)
      for (int i = 0; i < dim.x(); ++i) {
        const openvdb::Coord c = offset + openvdb::Coord(i, j, k);
        const std::size_t at =
            i + static_cast<std::size_t>(dim.x()) * (j + static_cast<std::size_t>(dim.y()) * k);
        float v = 0;
        grid.free[at] = acc.probeValue(c, v) ? 1 : 0;
        grid.values[at] = v;
      }
  });
  control.check();

  // Normals up the distance gradient: the winding of a mesh may be inverted or mixed.
  tbb::parallel_for(std::size_t(0), samples.size(), [&](std::size_t i) {
    openvdb::FloatGrid::ConstAccessor acc = level_set.getConstAccessor();
    openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor, openvdb::tools::BoxSampler>
        sampler(acc, level_set.transform());
    FitSample& s = samples[i];
    const Vec3 a = s.position + 0.5 * h * s.normal, b = s.position - 0.5 * h * s.normal;
    const double up = sampler.wsSample(openvdb::Vec3d(a.x, a.y, a.z)) -
                      sampler.wsSample(openvdb::Vec3d(b.x, b.y, b.z));
    if (up < 0) s.normal = -s.normal;
  });

  SplineFitOptions options;
  options.feature_scale = feature_scale;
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

namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

}  // namespace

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
    out.notices.push_back(number(100 * fit.report.lost_share) + " % of " + lost + " more than " +
                          number(SplineFitOptions{}.lost_fraction * feature_scale) +
                          " from the field: parts thinner than about the feature scale " +
                          number(feature_scale) + " are lost (" + remedy + ")");
  return out;
}

}  // namespace ridges
