// Issue 11's rotation invariance on every mesh of the shared real data: the mesh as it is and
// moved by a rotation plus translation give the same ridges (at least 90 % of each result's ridge
// length, per curvature, within 0.5 % of the diagonal of the other's). Skipped without
// ../shared/data, and in the sanitizer build (geometry, not memory: the same code runs there on
// the small meshes of test_fit.cpp; the armadillo alone would take minutes).
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>

#include "ridges/readers/mesh_files.hpp"
#include "support/shared_data.hpp"
#include "support/turned_mesh.hpp"

namespace ridges {
namespace {

class TurnedSharedMesh : public testing::TestWithParam<const char*> {};

TEST_P(TurnedSharedMesh, GivesTheSameRidgesTurned) {
#ifdef RIDGES_SANITIZED
  GTEST_SKIP() << "geometry only: runs in the release build";
#endif
  const std::filesystem::path data = test::shared_data();
  if (data.empty()) GTEST_SKIP() << "../shared/data is not here (a user's clone has none)";
  const std::filesystem::path path = data / "meshes" / GetParam();
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is not in the shared data";
  RunRequest request;
  request.options.min_confidence = 0.5;  // the CLI's default
  const test::TurnedMeshTrial trial =
      test::turned_mesh_trial(read_mesh_file(path.string()), request);
  const test::RidgeAgreement& a = trial.agreement;
  std::printf("%s: %zu and %zu ridges; max %.3f %.3f, min %.3f %.3f\n", GetParam(),
              trial.plain.result.ridges.size(), trial.moved.result.ridges.size(), a.share[0][0],
              a.share[0][1], a.share[1][0], a.share[1][1]);
  EXPECT_GT(trial.plain.result.ridges.size(), 10u);
  for (int k = 0; k < 2; ++k)
    for (int d = 0; d < 2; ++d) EXPECT_GE(a.share[k][d], 0.9) << (k ? "min" : "max") << " " << d;
}

// Every mesh of ../shared/data/meshes (its README).
INSTANTIATE_TEST_SUITE_P(RealData, TurnedSharedMesh,
                         testing::Values("armadillo.obj", "bunny.ply", "camel.off", "fandisk.off",
                                         "max-planck.obj", "moai.off", "screwdriver.off"),
                         [](const testing::TestParamInfo<const char*>& param) {
                           std::string name = param.param;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
}  // namespace ridges
