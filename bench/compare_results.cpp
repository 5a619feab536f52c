// How far two result files of the same surface agree (issue 11's measure, tests/support/
// ridge_agreement.hpp): the share of each one's ridge length, per curvature, within a tolerance
// (a fraction of the diagonal of both results' points; 0.005 unless given) of a ridge of the
// same curvature in the other. For comparing two builds, options or inputs moved back.
//   build/bin/compare_results A.json B.json [TOLERANCE]
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include "support/ridge_agreement.hpp"

using namespace ridges;

namespace {

struct Loaded {
  ExtractionResult result;
  std::size_t umbilics = 0;
};

Loaded load(const std::string& path, Box& bounds) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  const nlohmann::json j = nlohmann::json::parse(in);
  Loaded out;
  for (const auto& r : j.at("ridges")) {
    Ridge ridge;
    ridge.curvature = r.at("curvature") == "max" ? Curvature::Max : Curvature::Min;
    for (const auto& p : r.at("points")) {
      const Vec3 v{p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()};
      ridge.points.push_back(v);
      for (int a = 0; a < 3; ++a) {
        bounds.lo[a] = std::min(bounds.lo[a], v[a]);
        bounds.hi[a] = std::max(bounds.hi[a], v[a]);
      }
    }
    out.result.ridges.push_back(std::move(ridge));
  }
  out.umbilics = j.at("umbilics").size();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: compare_results A.json B.json [TOLERANCE]\n");
    return 2;
  }
  try {
    Box bounds{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
    const Loaded a = load(argv[1], bounds), b = load(argv[2], bounds);
    const double fraction = argc > 3 ? std::atof(argv[3]) : 0.005;
    const test::RidgeAgreement g =
        test::agreement(a.result, b.result, fraction * norm(bounds.hi - bounds.lo));
    std::printf("ridges %zu / %zu, umbilics %zu / %zu; within %g of the diagonal:\n",
                a.result.ridges.size(), b.result.ridges.size(), a.umbilics, b.umbilics, fraction);
    for (int k = 0; k < 2; ++k)
      std::printf("  %s: length %.4g / %.4g, A near B %.2f %%, B near A %.2f %%\n",
                  k == 0 ? "max" : "min", g.length[k][0], g.length[k][1], 100 * g.share[k][0],
                  100 * g.share[k][1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compare_results: %s\n", e.what());
    return 1;
  }
  return 0;
}
