// Rotation invariance of the mesh path (issue 11): each mesh is extracted as it is and moved by a
// fixed rotation plus translation (the placement moves its vertices before the field is made),
// the second result is moved back, and the two are compared: the share of each one's ridge length
// within 0.5 % of the diagonal of a ridge of the same curvature in the other (both directions),
// at the CLI's defaults (ridges under confidence 0.5 hidden). tests/test_rotation_invariance.cpp
// asserts the same on every shared mesh.
//   build/bin/bench_rotation_invariance MESH... [--seed N] [--min-confidence C] [--scale L]
//                                         [--resolution N]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "ridges/error.hpp"
#include "ridges/readers/mesh_files.hpp"
#include "support/turned_mesh.hpp"

using namespace ridges;

int main(int argc, char** argv) {
  std::vector<std::string> meshes;
  unsigned seed = 11;
  RunRequest request;
  request.options.min_confidence = 0.5;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--seed") && i + 1 < argc)
      seed = static_cast<unsigned>(std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--min-confidence") && i + 1 < argc)
      request.options.min_confidence = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--resolution") && i + 1 < argc)
      request.spec.resolution = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--scale") && i + 1 < argc)
      request.spec.scale = std::atof(argv[++i]);
    else
      meshes.push_back(argv[i]);
  }
  std::printf("%-16s %7s %7s %7s %7s %7s %7s %7s %7s %9s\n", "mesh", "ridges", "rotated", "max a",
              "max b", "min a", "min b", "s", "rot s", "scale");
  for (const std::string& path : meshes) {
    try {
      const test::TurnedMeshTrial trial =
          test::turned_mesh_trial(read_mesh_file(path), request, seed);
      const test::RidgeAgreement& a = trial.agreement;
      const std::string name = path.substr(path.find_last_of('/') + 1);
      std::printf("%-16s %7zu %7zu %6.1f%% %6.1f%% %6.1f%% %6.1f%% %7.2f %7.2f %9.3g\n",
                  name.c_str(), trial.plain.result.ridges.size(), trial.moved.result.ridges.size(),
                  100 * a.share[0][0], 100 * a.share[0][1], 100 * a.share[1][0],
                  100 * a.share[1][1], trial.seconds[0], trial.seconds[1],
                  trial.plain.options.feature_scale);
      std::fflush(stdout);
    } catch (const Error& e) {
      std::printf("%-16s error: %s\n", path.c_str(), e.what());
    }
  }
  return 0;
}
