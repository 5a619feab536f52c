// Dense grids and volumetric B-spline model files.
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "ridges/error.hpp"
#include "ridges/field/bspline_model_file.hpp"
#include "ridges/field/dense_grid.hpp"
#include "ridges/readers/load_source.hpp"
#include "ridges/run/extraction_run.hpp"
#include "support/meshed_surfaces.hpp"

namespace ridges {
namespace {

DenseGrid linear_grid(Index3 size, Vec3 spacing, Vec3 origin) {
  DenseGrid g{size, spacing, origin, {}};
  for (int k = 0; k < size[2]; ++k)
    for (int j = 0; j < size[1]; ++j)
      for (int i = 0; i < size[0]; ++i) {
        const Vec3 x = origin + Vec3{i * spacing.x, j * spacing.y, k * spacing.z};
        g.values.push_back(2 * x.x - 3 * x.y + 0.5 * x.z + 1);
      }
  return g;
}

TEST(DenseGrid, CoefficientsSitOnTheirVoxelCentres) {
  // A linear function is reproduced exactly where the knots are uniform, which needs each
  // coefficient at its voxel centre (Greville abscissa).
  const DenseGrid g = linear_grid({24, 22, 20}, {0.5, 0.25, 1.0}, {-3, 1, 2});
  const BSplineField f = make_grid_field(g, 5);
  const Box d = f.domain();
  EXPECT_DOUBLE_EQ(d.lo.x, -3 + 2 * 0.5);
  EXPECT_DOUBLE_EQ(d.hi.x, -3 + (24 - 1 - 2) * 0.5);
  // Away from the clamped ends (degree - 1 spans), values match the sampled linear function.
  int checked = 0;
  for (double t = 0.0; t <= 1.0; t += 0.05) {
    const Vec3 x = d.lo + t * d.size();
    bool inside = true;
    for (int a = 0; a < 3; ++a)
      inside &= x[a] >= d.lo[a] + 4 * g.spacing[a] && x[a] <= d.hi[a] - 4 * g.spacing[a];
    if (!inside) continue;
    EXPECT_NEAR(f.value(x), 2 * x.x - 3 * x.y + 0.5 * x.z + 1, 1e-12);
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

TEST(DenseGrid, RejectsNaNSmallGridsBadSpacingAndDegree) {
  DenseGrid g = linear_grid({8, 8, 8}, {1, 1, 1}, {0, 0, 0});
  g.values[3 + 8 * (2 + 8 * 1)] = std::nan("");
  try {
    make_grid_field(g);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("(3, 2, 1)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_grid_field(linear_grid({5, 8, 8}, {1, 1, 1}, {0, 0, 0}), 5), Error);
  EXPECT_THROW(make_grid_field(linear_grid({8, 8, 8}, {1, 0, 1}, {0, 0, 0})), Error);
  EXPECT_THROW(make_grid_field(linear_grid({8, 8, 8}, {1, 1, 1}, {0, 0, 0}), 8), Error);
  EXPECT_THROW(make_grid_field(linear_grid({8, 8, 8}, {1, 1, 1}, {0, 0, 0}), 2), Error);
}

TEST(BSplineModelFile, RoundTripsExactly) {
  const DenseGrid g = linear_grid({9, 8, 7}, {0.3, 0.7, 0.1}, {1, 2, 3});
  const BSplineField f = make_grid_field(g, 4);
  std::stringstream s;
  write_bspline_model(s, f, Interior::Above);
  const BSplineModel m = parse_bspline_model(s, "test.rbs");
  ASSERT_TRUE(m.interior.has_value());
  EXPECT_EQ(*m.interior, Interior::Above);
  EXPECT_EQ(m.field.degree(), (Index3{4, 4, 4}));
  for (double t : {0.1, 0.5, 0.77}) {
    const Vec3 x = f.domain().lo + t * f.domain().size();
    EXPECT_EQ(m.field.value(x), f.value(x));
  }
}

std::string model_error(const std::string& text) {
  std::istringstream in(text);
  try {
    parse_bspline_model(in, "m.rbs");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(BSplineModelFile, SaysWhatIsWrongAndWhere) {
  const std::string head = "ridges-bspline 1\ndegree 3 3 3\n";
  const std::string knots =
      "knots x 0 0 0 0 1 1 1 1\nknots y 0 0 0 0 1 1 1 1\nknots z 0 0 0 0 1 1 1 1\n";
  std::string values;
  for (int i = 0; i < 64; ++i) values += "0.5 ";
  EXPECT_EQ(model_error(head + knots + "coefficients 4 4 4\n" + values), "");
  EXPECT_NE(model_error("solid cube\n").find("not a Ridges B-spline model"), std::string::npos);
  EXPECT_NE(model_error("ridges-bspline 1\ndegree 9 3 3\n").find("m.rbs:2"), std::string::npos);
  EXPECT_NE(model_error(head + knots + "coefficients 4 4 4\n0.5 0.5").find("expected 64"),
            std::string::npos);
  EXPECT_NE(model_error(head + knots + "coefficients 5 4 4\n" + values + values.substr(0, 64))
                .find("expects 4"),
            std::string::npos);
  EXPECT_NE(model_error(head + knots + "coefficients 4 4 4\n" + values + "nan").find("unexpected"),
            std::string::npos);
  EXPECT_NE(model_error(head + "knots x 0 0 0 0 1 1 1 0.5\n" + knots.substr(24) +
                        "coefficients 4 4 4\n" + values)
                .find("non-decreasing"),
            std::string::npos);
  EXPECT_NE(
      model_error(head + knots + "coefficients 4 4 4\n" + values.substr(4) + "abc").find("'abc'"),
      std::string::npos);
}

TEST(LoadSource, ExplainsMissingAndUnsupportedSources) {
  SourceSpec spec;
  EXPECT_THROW(load_source(spec), Error);
  spec.path = "/nonexistent/file.rbs";
  EXPECT_THROW(load_source(spec), Error);
  spec.path = "";
  spec.polynomial = "x^2+y^2+z^2-1";
  EXPECT_THROW(load_source(spec), Error);  // no box
  spec.box = Box{{-2, -2, -2}, {2, 2, 2}};
  EXPECT_EQ(load_source(spec).surface.interior, Interior::Below);
  spec.iso = std::nan("");
  EXPECT_THROW(load_source(spec), Error);
}

}  // namespace
}  // namespace ridges

namespace ridges {
namespace {

// The progress bar: a mesh is fitted while it loads (most of its time), so loading takes 70 % of
// the bar; a polynomial loads at once and takes 10 %. Reports never go back.
std::vector<std::pair<std::string, double>> progress_of(const RunRequest& request) {
  std::vector<std::pair<std::string, double>> seen;
  std::mutex m;
  const RunControl control(nullptr, [&](const char* stage, double f) {
    const std::lock_guard<std::mutex> lock(m);
    seen.emplace_back(stage, f);
  });
  run_extraction(request, control);
  return seen;
}

double where_stage_starts(const std::vector<std::pair<std::string, double>>& seen,
                          const std::string& stage) {
  for (const auto& [s, f] : seen)
    if (s == stage) return f;
  return -1;
}

TEST(RunExtraction, MeshesGiveMostOfTheProgressBarToTheirFit) {
  RunRequest mesh;
  mesh.mesh = test::meshed_ellipsoid(3, 2, 1, 30);
  RunRequest polynomial;
  polynomial.spec.polynomial = "x^2/9+y^2/4+z^2-1";
  polynomial.spec.box = Box{{-3.3, -2.2, -1.1}, {3.3, 2.2, 1.1}};
  for (const auto& [request, load_end] : {std::pair{&mesh, 0.7}, std::pair{&polynomial, 0.1}}) {
    const auto seen = progress_of(*request);
    EXPECT_DOUBLE_EQ(where_stage_starts(seen, "cells"), load_end);
    EXPECT_EQ(seen.back().second, 1.0);
    // Stages run in order; within the parallel stages reports may interleave, so only the
    // stage starts are checked for order.
    EXPECT_LT(where_stage_starts(seen, "loading"), where_stage_starts(seen, "cells"));
    EXPECT_LT(where_stage_starts(seen, "cells"), where_stage_starts(seen, "tracing"));
  }
}

}  // namespace
}  // namespace ridges
