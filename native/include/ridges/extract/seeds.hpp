// Seed points for tracing, found on a sampling of the surface. Each retained knot-span cell is
// cut into sub-cells no wider than the seed spacing (neighbouring cells share the samples on
// their common edges); where a sub-cell's corners straddle the isovalue, the surface points on
// its edges are chained into the loop(s) where the surface crosses the sub-cell's faces. Around
// each loop:
//  - a sign change of phi_i between neighbours (t_i aligned) brackets a ridge: a crossing seed;
//  - a half turn of t1 encloses an umbilic, refined by Newton;
//  - a full turn of grad_S k_i encloses a critical point of k_i (a ridge point), refined by Newton.
#pragma once

#include <optional>
#include <vector>

#include "ridges/extract/extraction_result.hpp"
#include "ridges/extract/surface_cells.hpp"
#include "ridges/run_control.hpp"
#include "ridges/surface/surface.hpp"

namespace ridges {

struct SeedOptions {
  double spacing = 0;  // sub-cell size
  double diagonal = 1;
  // A sample whose |grad f| is below this has no usable tangent plane (skipped and counted).
  double gradient_floor = 0;
  double flat_curvature = 0;  // absolute: samples with |k1|, |k2| below it are skipped
  // k1 - k2 below this is umbilic within the source's noise (confidence.hpp; 0: exact): such
  // samples are counted (noise_umbilic_samples) for the genericity check, nothing more.
  double curvature_noise = 0;
  bool curvature[2] = {true, true};  // max, min
  // Where the surface can be (surface_extent.hpp): cells are sampled only inside it.
  std::optional<Box> extent;
  // Whole cells of one size are sampled in blocks of up to this many along each axis, sharing
  // the samples on their common edges (the seeds are the same for any value; 1: cell by cell).
  int block_cells = 8;
};

// Two surface points between which phi of `curvature` changes sign, t aligned to `orient`.
struct CrossingSeed {
  Curvature curvature;
  Vec3 a, b;
  Vec3 orient;
  double phi_a, phi_b;
};

struct CriticalPointSeed {
  Curvature curvature;
  Vec3 position;
};

struct SeedSet {
  std::vector<CrossingSeed> crossings;
  std::vector<CriticalPointSeed> critical_points;
  std::vector<Vec3> umbilics;  // refined, possibly repeated
  long long sub_cells = 0, surface_samples = 0, zero_gradient_samples = 0, umbilic_like_samples = 0;
  long long flat_samples = 0;  // of the umbilic-like ones, those below flat_curvature
  // Curved samples with k1 - k2 within the curvature noise (SeedOptions::curvature_noise).
  long long noise_umbilic_samples = 0;
  long long ridge_everywhere[2] = {0, 0};  // samples where phi_i and its scale vanish together
};

// The seed stage (the lattice is in surface_loops.cpp, the Newton refinements in
// seed_refinement.hpp). Seeds come in cell order, whatever the number of threads.
SeedSet find_seeds(const Surface& s, const SurfaceCells& cells, const SeedOptions& options,
                   const RunControl& control);

}  // namespace ridges
