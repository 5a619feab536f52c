// Does a volume's result survive a coarser scan of the same object (issue 11)? The volume as it
// is and block-averaged 2x2x2 (half the resolution, as a coarser scanner would see it) are both
// extracted at the CLI's defaults, and compared: the share of each one's ridge length within
// 0.5 % of the diagonal of a ridge of the same curvature in the other (both directions).
//   build/bin/bench_block_average VOLUME --iso A [--scale L] [--min-confidence C]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "ridges/error.hpp"
#include "ridges/readers/file_type.hpp"
#include "ridges/readers/volume_files.hpp"
#include "ridges/readers/volume_noise.hpp"
#include "ridges/run/extraction_run.hpp"
#include "support/raw_volume.hpp"
#include "support/ridge_agreement.hpp"

using namespace ridges;

int main(int argc, char** argv) {
  std::string path;
  RunRequest request;
  request.options.min_confidence = 0.5;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--iso") && i + 1 < argc)
      request.spec.iso = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--scale") && i + 1 < argc)
      request.spec.scale = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--min-confidence") && i + 1 < argc)
      request.options.min_confidence = std::atof(argv[++i]);
    else
      path = argv[i];
  }
  try {
    const FileType type = file_type(path);
    const VolumeData volume = type == FileType::Nifti ? read_nifti(path) : read_nrrd(path);
    const DenseGrid half = block_means(volume.grid, {2, 2, 2});
    // The block average as a raw file in the volume's own frame (its orientation is dropped
    // from both, so they stay comparable).
    const std::string raw = (std::filesystem::temp_directory_path() / "ridges_block.raw").string();
    const std::string full = (std::filesystem::temp_directory_path() / "ridges_full.raw").string();
    RunRequest a = request, b = request;
    test::write_raw_volume(volume.grid, full, a.spec);
    test::write_raw_volume(half, raw, b.spec);
    const auto t0 = std::chrono::steady_clock::now();
    const RunResult ra = run_extraction(a);
    const auto t1 = std::chrono::steady_clock::now();
    const RunResult rb = run_extraction(b);
    const auto t2 = std::chrono::steady_clock::now();
    std::filesystem::remove(raw);
    std::filesystem::remove(full);
    const Vec3 extent{volume.grid.spacing.x * (volume.grid.size[0] - 1),
                      volume.grid.spacing.y * (volume.grid.size[1] - 1),
                      volume.grid.spacing.z * (volume.grid.size[2] - 1)};
    const test::RidgeAgreement m = test::agreement(ra.result, rb.result, 0.005 * norm(extent));
    std::printf("%-10s %8s %8s %8s %7s %7s %7s %7s %7s %7s\n", "", "ridges", "umbilics", "scale",
                "max a", "max b", "min a", "min b", "s", "half s");
    std::printf("%-10s %8zu %8zu %8.3g\n", "full", ra.result.ridges.size(),
                ra.result.umbilics.size(), ra.options.feature_scale);
    std::printf("%-10s %8zu %8zu %8.3g %6.1f%% %6.1f%% %6.1f%% %6.1f%% %7.1f %7.1f\n", "half",
                rb.result.ridges.size(), rb.result.umbilics.size(), rb.options.feature_scale,
                100 * m.share[0][0], 100 * m.share[0][1], 100 * m.share[1][0], 100 * m.share[1][1],
                std::chrono::duration<double>(t1 - t0).count(),
                std::chrono::duration<double>(t2 - t1).count());
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_block_average: %s\n", e.what());
    return 1;
  }
  return 0;
}
