// Rotation invariance of the mesh path (issue 11): each mesh is extracted as it is and moved by a
// fixed rotation plus translation (the placement moves its vertices before the field is made),
// the second result is moved back, and the two are compared: the share of each one's ridge length
// within 0.5 % of the diagonal of a ridge of the same curvature in the other (both directions),
// at the CLI's defaults (ridges under confidence 0.5 hidden).
//   build/bin/bench_rotation_invariance MESH... [--seed N] [--min-confidence C] [--scale L]
//                                         [--resolution N]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "ridges/error.hpp"
#include "ridges/readers/mesh_files.hpp"
#include "ridges/run/extraction_run.hpp"
#include "support/geometry_support.hpp"
#include "support/ridge_agreement.hpp"

using namespace ridges;

int main(int argc, char** argv) {
  std::vector<std::string> meshes;
  unsigned seed = 11;
  double min_confidence = 0.5, scale = 0;
  int resolution = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--seed") && i + 1 < argc)
      seed = static_cast<unsigned>(std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--min-confidence") && i + 1 < argc)
      min_confidence = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--resolution") && i + 1 < argc)
      resolution = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--scale") && i + 1 < argc)
      scale = std::atof(argv[++i]);
    else
      meshes.push_back(argv[i]);
  }
  std::printf("%-16s %7s %7s %7s %7s %7s %7s %7s %7s %9s %9s\n", "mesh", "ridges", "rotated",
              "max a", "max b", "min a", "min b", "s", "rot s", "scale", "rot scale");
  for (const std::string& path : meshes) {
    try {
      TriangleMesh mesh = read_mesh_file(path);
      const std::vector<Vec3> vertices = vertices_of(mesh);
      Vec3 lo = vertices[0], hi = vertices[0];
      for (const Vec3& p : vertices)
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::min(lo[a], p[a]);
          hi[a] = std::max(hi[a], p[a]);
        }
      const double diagonal = norm(hi - lo);
      std::mt19937_64 rng(seed);
      const test::Rotation R = test::random_rotation(rng);
      const Vec3 t = 0.1 * diagonal * Vec3{0.3, -0.5, 0.8};
      RunRequest request;
      request.mesh = std::move(mesh);  // placed before the field is made (placement.hpp)
      request.spec.scale = scale;
      request.spec.resolution = resolution;
      request.options.min_confidence = min_confidence;
      auto t0 = std::chrono::steady_clock::now();
      const RunResult plain = run_extraction(request);
      auto t1 = std::chrono::steady_clock::now();
      Placement placement;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) placement.m[i][j] = R.r[i][j];
        placement.m[i][3] = t[i];
      }
      request.placement = placement;
      RunResult moved = run_extraction(request);
      auto t2 = std::chrono::steady_clock::now();
      for (Ridge& r : moved.result.ridges)
        for (Vec3& p : r.points) p = R.apply_inverse(p - t);
      const test::RidgeAgreement a = test::agreement(plain.result, moved.result, 0.005 * diagonal);
      std::string name = path.substr(path.find_last_of('/') + 1);
      std::printf("%-16s %7zu %7zu %6.1f%% %6.1f%% %6.1f%% %6.1f%% %7.2f %7.2f %9.3g %9.3g\n",
                  name.c_str(), plain.result.ridges.size(), moved.result.ridges.size(),
                  100 * a.share[0][0], 100 * a.share[0][1], 100 * a.share[1][0],
                  100 * a.share[1][1], std::chrono::duration<double>(t1 - t0).count(),
                  std::chrono::duration<double>(t2 - t1).count(), plain.options.feature_scale,
                  moved.options.feature_scale);
      std::fflush(stdout);
    } catch (const Error& e) {
      std::printf("%-16s error: %s\n", path.c_str(), e.what());
    }
  }
  return 0;
}
