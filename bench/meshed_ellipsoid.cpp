// The meshed ellipsoid of issue 11 against its closed-form ridges, as a figure:
//   build/bin/bench_meshed_ellipsoid [samples along the longest side] [rotation seed, 0: none]
//                                    [--scale L] [--resolution N]
// Prints ridge count, the share of ridge length within 0.5 % of the diagonal of a true ridge of
// the same curvature, the share of the true ridges covered, the umbilics, and the times.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "ridges/extract/extract_ridges.hpp"
#include "ridges/readers/mesh_source.hpp"
#include "ridges/run/extraction_run.hpp"
#include "ridges/run/placement.hpp"
#include "support/ellipsoid_ridges.hpp"
#include "support/meshed_surfaces.hpp"

using namespace ridges;

int main(int argc, char** argv) {
  int samples = 100;
  unsigned seed = 0;
  SourceSpec spec;
  int positional = 0;
  bool project = false;
  const char* write = nullptr;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--scale") && i + 1 < argc) {
      spec.scale = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--resolution") && i + 1 < argc) {
      spec.resolution = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--write") && i + 1 < argc) {
      write = argv[++i];  // the mesh as OFF, for the CLI
    } else if (!std::strcmp(argv[i], "--project")) {
      project = true;  // vertices moved onto the ellipsoid (along the ray from its centre)
    } else if (positional++ == 0) {
      samples = std::atoi(argv[i]);
    } else {
      seed = static_cast<unsigned>(std::atoi(argv[i]));
    }
  }
  test::Rotation R;
  Vec3 t;
  if (seed) {
    std::mt19937_64 rng(seed);
    R = test::random_rotation(rng);
    t = {0.3, -0.2, 0.7};
  }
  TriangleMesh mesh = test::meshed_ellipsoid(3, 2, 1, samples);
  for (std::size_t i = 0; i < mesh.xyz.size(); i += 3) {
    Vec3 p{mesh.xyz[i], mesh.xyz[i + 1], mesh.xyz[i + 2]};
    if (project) p = (1 / std::sqrt(p.x * p.x / 9 + p.y * p.y / 4 + p.z * p.z)) * p;
    p = R.apply(p) + t;
    for (int a = 0; a < 3; ++a) mesh.xyz[i + a] = static_cast<float>(p[a]);
  }
  if (write) {
    std::FILE* f = std::fopen(write, "w");
    if (!f) return 1;
    std::fprintf(f, "OFF\n%zu %zu 0\n", mesh.xyz.size() / 3, mesh.faces.size() / 3);
    for (std::size_t i = 0; i < mesh.xyz.size(); i += 3)
      std::fprintf(f, "%.9g %.9g %.9g\n", mesh.xyz[i], mesh.xyz[i + 1], mesh.xyz[i + 2]);
    for (std::size_t i = 0; i < mesh.faces.size(); i += 3)
      std::fprintf(f, "3 %d %d %d\n", mesh.faces[i], mesh.faces[i + 1], mesh.faces[i + 2]);
    std::fclose(f);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const LoadedSource src = mesh_to_surface(mesh, spec);
  const auto t1 = std::chrono::steady_clock::now();
  ExtractionOptions o;
  if (const char* e = std::getenv("MIN_CONFIDENCE")) o.min_confidence = std::atof(e);
  ExtractionResult r = extract_ridges(src.surface, options_for_source(o, src));
  to_world(r, nullptr, src.world_from_field, std::nullopt);
  const auto t2 = std::chrono::steady_clock::now();
  const test::EllipsoidRidges truth(3, 2, 1);
  truth.move_back(r, R, t);
  const double d = truth.diagonal();
  const test::EllipsoidMatch m = truth.match(r);
  if (std::getenv("PRINT_RIDGES"))
    for (const Ridge& ridge : r.ridges) {
      ExtractionResult one;
      one.ridges = {ridge};
      const test::EllipsoidMatch mm = truth.match(one, 0.005 * d, 0.01 * d);
      std::printf("  %s length %.3f confidence %.3f on %.0f %%\n", to_string(ridge.curvature),
                  ridge.length, ridge.confidence,
                  100 * mm.length_on[ridge.curvature == Curvature::Max ? 0 : 1]);
    }
  for (const Umbilic& u : r.umbilics)
    if (std::getenv("PRINT_RIDGES")) std::printf("  umbilic confidence %.3f\n", u.confidence);
  std::printf("meshed ellipsoid: %d samples, %zu triangles, rotation %u, feature scale %.4g\n",
              samples, mesh.faces.size() / 3, seed, src.feature_scale);
  for (const std::string& n : src.notices) std::printf("  notice: %s\n", n.c_str());
  std::printf(
      "ridges %zu; length on a true ridge: max %.1f %%, min %.1f %%; covered: max %.1f %%, "
      "min %.1f %%\n",
      m.ridges, 100 * m.length_on[0], 100 * m.length_on[1], 100 * m.covered[0], 100 * m.covered[1]);
  std::printf("umbilics %zu: %zu near, %zu spurious, worst true one %.4f (%.2f %% of diagonal)\n",
              r.umbilics.size(), m.umbilics_near, m.umbilics_spurious, m.worst_umbilic,
              100 * m.worst_umbilic / d);
  std::printf("seconds: field %.2f, extraction %.2f\n",
              std::chrono::duration<double>(t1 - t0).count(),
              std::chrono::duration<double>(t2 - t1).count());
  return 0;
}
