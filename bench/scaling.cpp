// How cost grows with resolution (issue 14): the same shape, the ellipsoid x^2/9 + y^2/4 + z^2 = 1
// sampled as a float32 raw volume with N voxels along its longest side, read and extracted as a
// user's scan would be (load_source, the defaults of options_for_source). Per N: the volume's
// voxels and surface cells, the median seconds of loading (reading, noise measure, field) and of
// each extraction stage, and the peak memory of the process; then the exponents per doubling
// (log2 of the ratio: 2 grows as the surface, 3 as the volume).
//   build/bin/bench_scaling [runs (default 3)] [N ...] (default 64 128 256 512)
// Every run is a child process (fork), so that its peak memory is its own.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "median.hpp"
#include "ridges/extract/extract_ridges.hpp"
#include "ridges/readers/load_source.hpp"
#include "ridges/run/extraction_run.hpp"

using namespace ridges;
using bench::median;

namespace {

// The sampled box: the ellipsoid and a margin of 0.5 (4.5 voxels at N = 64; within 3 of the
// box, a degree-5 B-spline of the samples no longer reproduces the quadratic, and ridges appear).
constexpr double kHalf[3] = {3.5, 2.5, 1.5};

Index3 volume_size(int n) {
  const double h = 2 * kHalf[0] / (n - 1);
  return {n, static_cast<int>(std::lround(2 * kHalf[1] / h)) + 1,
          static_cast<int>(std::lround(2 * kHalf[2] / h)) + 1};
}

// Writes the samples; returns the spacing.
double write_volume(const std::string& path, int n) {
  const Index3 s = volume_size(n);
  const double h = 2 * kHalf[0] / (n - 1);
  std::ofstream out(path, std::ios::binary);
  std::vector<float> row(static_cast<std::size_t>(s[0]));
  for (int k = 0; k < s[2]; ++k)
    for (int j = 0; j < s[1]; ++j) {
      const double y = -kHalf[1] + j * h, z = -kHalf[2] + k * h;
      for (int i = 0; i < s[0]; ++i) {
        const double x = -kHalf[0] + i * h;
        row[static_cast<std::size_t>(i)] = static_cast<float>(x * x / 9 + y * y / 4 + z * z - 1);
      }
      out.write(reinterpret_cast<const char*>(row.data()),
                static_cast<std::streamsize>(row.size() * sizeof(float)));
    }
  return h;
}

// What one run reports to the parent: load seconds, the stages, the counts, the peak in KB.
struct Figures {
  double load = 0;
  std::vector<std::pair<std::string, double>> stages;
  long long ridges = 0, umbilics = 0, cells = 0, peak_kb = 0, hidden = 0, skipped = 0;
  double max_length = 0, min_length = 0;  // of the ridges shown (the exact ones: 25.6 and 13.4)
};

int run_child(const std::string& path, int n, double h, int fd) {
  SourceSpec spec;
  spec.path = path;
  spec.iso = 0.0;
  spec.interior = Interior::Below;
  spec.raw.size = volume_size(n);
  spec.raw.type = "float32";
  spec.raw.spacing = {h, h, h};
  spec.raw.origin = {-kHalf[0], -kHalf[1], -kHalf[2]};
  const auto t0 = std::chrono::steady_clock::now();
  const LoadedSource src = load_source(spec);
  const double load = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ExtractionOptions o;
  o.min_confidence = 0.5;  // the CLI's default: its skip of weak seeds is part of the cost
  const ExtractionResult r = extract_ridges(src.surface, options_for_source(o, src));
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::string text = std::to_string(load) + "\n";
  for (const auto& [name, sec] : r.stats.stages) text += name + " " + std::to_string(sec) + "\n";
  double length[2] = {0, 0};
  for (const Ridge& ridge : r.ridges)
    length[ridge.curvature == Curvature::Max ? 0 : 1] += ridge.length;
  text += "#hidden " + std::to_string(r.stats.ridges_below_confidence) + "\n#skipped " +
          std::to_string(r.stats.seeds_below_confidence) + "\n";
  text += "#max_length " + std::to_string(length[0]) + "\n#min_length " +
          std::to_string(length[1]) + "\n";
  // Counts are marked so that they cannot be taken for stages (there are stages "cells" and
  // "umbilics").
  text += "#ridges " + std::to_string(r.ridges.size()) + "\n#umbilics " +
          std::to_string(r.umbilics.size()) + "\n#cells " + std::to_string(r.stats.cells_retained) +
          "\n#peak " + std::to_string(usage.ru_maxrss) + "\n";
  return write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) ? 0 : 1;
}

bool run_once(const std::string& path, int n, double h, Figures& f) {
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) return false;
  const pid_t pid = fork();
  if (pid == 0) {
    close(pipe_fd[0]);
    int code = 1;
    try {
      code = run_child(path, n, h, pipe_fd[1]);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "N %d: %s\n", n, e.what());
    }
    _exit(code);
  }
  close(pipe_fd[1]);
  std::string text;
  char buffer[4096];
  for (ssize_t got; (got = read(pipe_fd[0], buffer, sizeof buffer)) > 0;) text.append(buffer, got);
  close(pipe_fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return false;
  std::size_t at = 0;
  auto line = [&]() {
    const std::size_t end = text.find('\n', at);
    std::string l = text.substr(at, end - at);
    at = end + 1;
    return l;
  };
  f = {};
  f.load = std::stod(line());
  while (at < text.size()) {
    const std::string l = line();
    const std::size_t space = l.find(' ');
    const std::string name = l.substr(0, space);
    const double value = std::stod(l.substr(space + 1));
    if (name == "#ridges") {
      f.ridges = static_cast<long long>(value);
    } else if (name == "#umbilics") {
      f.umbilics = static_cast<long long>(value);
    } else if (name == "#cells") {
      f.cells = static_cast<long long>(value);
    } else if (name == "#hidden") {
      f.hidden = static_cast<long long>(value);
    } else if (name == "#skipped") {
      f.skipped = static_cast<long long>(value);
    } else if (name == "#max_length") {
      f.max_length = value;
    } else if (name == "#min_length") {
      f.min_length = value;
    } else if (name == "#peak") {
      f.peak_kb = static_cast<long long>(value);
    } else {
      f.stages.emplace_back(name, value);
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  std::vector<int> sizes;
  for (int i = 2; i < argc; ++i) sizes.push_back(std::max(16, std::atoi(argv[i])));
  if (sizes.empty()) sizes = {64, 128, 256, 512};
  const std::string path = "/tmp/ridges_bench_scaling_" + std::to_string(getpid()) + ".raw";
  struct Row {
    int n;
    long long voxels, cells, ridges, umbilics;
    double load, extraction, peak_mb;
    std::map<std::string, double> stages;
  };
  std::vector<Row> rows;
  std::vector<std::string> order;
  for (int n : sizes) {
    const double h = write_volume(path, n);
    const Index3 s = volume_size(n);
    std::vector<Figures> all;
    for (int r = 0; r < runs; ++r) {
      Figures f;
      if (!run_once(path, n, h, f)) {
        std::fprintf(stderr, "N %d: the run failed\n", n);
        std::remove(path.c_str());
        return 1;
      }
      all.push_back(f);
    }
    Row row{n,
            static_cast<long long>(s[0]) * s[1] * s[2],
            all[0].cells,
            all[0].ridges,
            all[0].umbilics,
            0,
            0,
            0,
            {}};
    std::vector<double> load, extraction, peak;
    for (const Figures& f : all) {
      load.push_back(f.load);
      double sum = 0;
      for (const auto& [name, sec] : f.stages) sum += sec;
      extraction.push_back(sum);
      peak.push_back(static_cast<double>(f.peak_kb) / 1024);
    }
    for (const auto& [name, sec] : all[0].stages) {
      if (std::find(order.begin(), order.end(), name) == order.end()) order.push_back(name);
      std::vector<double> v;
      for (const Figures& f : all)
        for (const auto& [other, value] : f.stages)
          if (other == name) v.push_back(value);
      row.stages[name] = median(v);
    }
    row.load = median(load);
    row.extraction = median(extraction);
    row.peak_mb = median(peak);
    rows.push_back(row);
    std::printf(
        "N %4d: %5d x %4d x %4d = %10lld voxels, %8lld surface cells, %lld ridges (length max "
        "%.2f, min %.2f; %lld hidden by confidence, %lld seeds skipped), %lld umbilics; load %.3f "
        "s, extraction %.3f s, peak %.0f MB (medians "
        "of %d)\n",
        n, s[0], s[1], s[2], row.voxels, row.cells, row.ridges, all[0].max_length,
        all[0].min_length, all[0].hidden, all[0].skipped, row.umbilics, row.load, row.extraction,
        row.peak_mb, runs);
    std::printf("        ");
    for (const std::string& name : order) std::printf(" %s %.3f", name.c_str(), row.stages[name]);
    std::printf("\n");
    std::fflush(stdout);
  }
  std::remove(path.c_str());
  std::printf("exponents per doubling (log2 of the ratio; surface 2, volume 3):\n");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const Row &a = rows[i - 1], &b = rows[i];
    const double doublings = std::log2(static_cast<double>(b.n) / a.n);
    auto e = [&](double x, double y) { return x > 0 && y > 0 ? std::log2(y / x) / doublings : 0; };
    std::printf("  %d -> %d: voxels %.2f, surface cells %.2f, load %.2f, extraction %.2f", a.n, b.n,
                e(static_cast<double>(a.voxels), static_cast<double>(b.voxels)),
                e(static_cast<double>(a.cells), static_cast<double>(b.cells)), e(a.load, b.load),
                e(a.extraction, b.extraction));
    for (const std::string& name : order) {
      if (!a.stages.count(name) || !b.stages.count(name)) continue;
      std::printf(", %s %.2f", name.c_str(), e(a.stages.at(name), b.stages.at(name)));
    }
    std::printf(", peak memory %.2f\n", e(a.peak_mb, b.peak_mb));
  }
  return 0;
}
