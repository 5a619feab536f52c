// Issue 11's rotation-invariance trial, shared by its test and its bench: a mesh extracted as it
// is and again moved by a fixed rotation plus translation (the placement moves its vertices
// before the field is made, as Blender's object matrix does), the second result moved back, and
// the two compared by ridge_agreement.hpp at 0.5 % of the mesh's diagonal.
#pragma once

#include <algorithm>
#include <chrono>
#include <random>

#include "ridges/run/extraction_run.hpp"
#include "support/geometry_support.hpp"
#include "support/ridge_agreement.hpp"

namespace ridges::test {

struct TurnedMeshTrial {
  RunResult plain, moved;  // moved: back in the plain mesh's coordinates
  RidgeAgreement agreement;
  double seconds[2] = {0, 0};
};

inline TurnedMeshTrial turned_mesh_trial(const TriangleMesh& mesh, RunRequest request,
                                         unsigned seed = 11) {
  const std::vector<Vec3> vertices = vertices_of(mesh);
  Vec3 lo = vertices[0], hi = vertices[0];
  for (const Vec3& p : vertices)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  const double diagonal = norm(hi - lo);
  std::mt19937_64 rng(seed);
  const Rotation R = random_rotation(rng);
  const Vec3 t = 0.1 * diagonal * Vec3{0.3, -0.5, 0.8};

  TurnedMeshTrial out;
  request.mesh = mesh;
  auto t0 = std::chrono::steady_clock::now();
  out.plain = run_extraction(request);
  auto t1 = std::chrono::steady_clock::now();
  Placement placement;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) placement.m[i][j] = R.r[i][j];
    placement.m[i][3] = t[i];
  }
  request.placement = placement;
  out.moved = run_extraction(request);
  auto t2 = std::chrono::steady_clock::now();
  for (Ridge& r : out.moved.result.ridges)
    for (Vec3& p : r.points) p = R.apply_inverse(p - t);
  for (Umbilic& u : out.moved.result.umbilics) u.position = R.apply_inverse(u.position - t);
  out.agreement = agreement(out.plain.result, out.moved.result, 0.005 * diagonal);
  out.seconds[0] = std::chrono::duration<double>(t1 - t0).count();
  out.seconds[1] = std::chrono::duration<double>(t2 - t1).count();
  return out;
}

}  // namespace ridges::test
