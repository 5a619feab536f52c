// Benchmark: the whole extraction on the paper's Fig. 6 surfaces (tangle, smooth dodecahedron,
// ellipsoid), in-process. Prints the median over runs of the total and of each stage.
// Usage: bench_extract [runs]   (default 5). The whole-process time, CLI start-up and output
// included, is measured by bench/extract_paper_surfaces.sh.
#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "median.hpp"
#include "ridges/extract/extract_ridges.hpp"
#include "ridges/field/polynomial_field.hpp"

using namespace ridges;
using bench::median;

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  struct Case {
    const char* name;
    const char* text;
    double half;
  } cases[] = {{"tangle", "x^4-5*x^2+y^4-5*y^2+z^4-5*z^2+11.8", 3.0},
               {"dodecahedron", "x^6+y^6+z^6+20*(x^4*y^2+y^4*z^2+z^4*x^2)-1", 1.2},
               {"ellipsoid", "x^2/9+y^2/4+z^2-1", 3.5}};
  for (const Case& c : cases) {
    const Surface s{
        std::make_shared<BSplineField>(make_polynomial_field(
            parse_polynomial(c.text), Box{{-c.half, -c.half, -c.half}, {c.half, c.half, c.half}})),
        0.0, Interior::Below};
    std::vector<double> total;
    std::map<std::string, std::vector<double>> stages;
    std::vector<std::string> order;
    ExtractionResult last;
    for (int r = 0; r < runs; ++r) {
      last = extract_ridges(s);
      total.push_back(last.stats.seconds);
      for (const auto& [name, sec] : last.stats.stages) {
        if (!stages.count(name)) order.push_back(name);
        stages[name].push_back(sec);
      }
    }
    std::size_t points = 0;
    for (const Ridge& r : last.ridges) points += r.points.size();
    std::printf(
        "%-13s median %.3f s over %d runs (%d threads): %zu ridges, %zu points, %zu umbilics\n",
        c.name, median(total), runs, last.stats.threads, last.ridges.size(), points,
        last.umbilics.size());
    for (const std::string& name : order)
      std::printf("    %-10s %.3f s\n", name.c_str(), median(stages[name]));
  }
  return 0;
}
