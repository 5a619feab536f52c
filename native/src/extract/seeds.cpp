#include "ridges/extract/seeds.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "ridges/extract/loop_turning.hpp"
#include "ridges/extract/seed_refinement.hpp"
#include "ridges/extract/umbilic_geometry.hpp"
#include "ridges/surface/surface_projection.hpp"
#include "surface_loops.hpp"

namespace ridges {

namespace {

// What one work unit finds; merged in unit order, so the seeds do not depend on the threads.
struct UnitResult {
  std::vector<CrossingSeed> crossings;
  std::vector<CriticalPointSeed> critical_points;
  std::vector<Vec3> umbilics;
  long long sub_cells = 0, surface_samples = 0, zero_gradient_samples = 0, umbilic_like_samples = 0;
  long long flat_samples = 0, noise_umbilic_samples = 0;
  long long ridge_everywhere[2] = {0, 0};
};

// The seed detectors of one unit: each lattice sample is judged once, each loop read for ridge
// crossings, critical points of k_i and umbilics.
class UnitSeeds {
 public:
  UnitSeeds(const Surface& s, const SeedOptions& o) : s_(s), o_(o) {}
  // Where what follows goes (a block's cells each have their own result).
  void into(UnitResult& out) { out_ = &out; }

  LoopSample make_sample(Vec3 p) {
    LoopSample sample;
    sample.p = p;
    sample.valid = compute_monge_jet(s_.field->evaluate(p, 3), s_.interior, sample.m) &&
                   sample.m.gradient_norm > o_.gradient_floor;
    ++out_->surface_samples;
    if (!sample.valid) {
      ++out_->zero_gradient_samples;
      return sample;
    }
    const MongeJet& m = sample.m;
    const double scale = std::abs(m.k1) + std::abs(m.k2) + 1.0 / o_.diagonal;
    sample.umbilic_like =
        m.k1 - m.k2 < 1e-6 * scale || std::max(std::abs(m.k1), std::abs(m.k2)) < o_.flat_curvature;
    if (sample.umbilic_like) ++out_->umbilic_like_samples;
    // Flat within the noise too: where both curvatures are below it, k1 = k2 means nothing.
    const bool flat =
        std::max(std::abs(m.k1), std::abs(m.k2)) < std::max(o_.flat_curvature, o_.curvature_noise);
    if (flat) ++out_->flat_samples;
    if (!flat && m.k1 - m.k2 < std::max(1e-6 * scale, o_.curvature_noise))
      ++out_->noise_umbilic_samples;
    for (int c = 0; c < 2; ++c)
      if (std::abs(c == 0 ? m.phi1 : m.phi2) < 1e-7 * scale * scale) ++out_->ridge_everywhere[c];
    return sample;
  }

  void on_loop(const std::vector<LoopSample>& samples, const std::vector<int>& loop,
               double cell_diagonal) {
    Vec3 normal_sum{}, centroid{};
    bool any_umbilic_like = false;
    for (int id : loop) {
      if (!samples[id].valid) return;
      normal_sum = normal_sum + samples[id].m.normal;
      centroid = centroid + samples[id].p;
      any_umbilic_like |= samples[id].umbilic_like;
    }
    centroid = (1.0 / loop.size()) * centroid;
    if (norm(normal_sum) < 0.5 * loop.size()) return;  // the surface folds within the sub-cell
    const Vec3 n = normalized(normal_sum);
    Vec3 e1 = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    e1 = normalized(e1 - dot(e1, n) * n);
    const Vec3 e2 = cross(n, e1);
    const double newton_tolerance = 1e-12 * o_.diagonal;
    const std::size_t L = loop.size();

    for (int c = 0; c < 2; ++c) {
      if (!o_.curvature[c]) continue;
      const Curvature curvature = c == 0 ? Curvature::Max : Curvature::Min;
      // Ridge crossings between neighbours along the loop.
      for (std::size_t q = 0; q < L; ++q) {
        const LoopSample& a = samples[loop[q]];
        const LoopSample& b = samples[loop[(q + 1) % L]];
        if (a.umbilic_like || b.umbilic_like) continue;
        const Vec3 ta = c == 0 ? a.m.t1 : a.m.t2, tb = c == 0 ? b.m.t1 : b.m.t2;
        const double align = dot(ta, tb);
        if (std::abs(align) < 0.7) continue;  // directions turn too fast to compare signs
        const double phi_a = c == 0 ? a.m.phi1 : a.m.phi2;
        const double phi_b = (c == 0 ? b.m.phi1 : b.m.phi2) * (align < 0 ? -1 : 1);
        if ((phi_a < 0) != (phi_b < 0) && phi_a != 0 && phi_b != 0)
          out_->crossings.push_back({curvature, a.p, b.p, ta, phi_a, phi_b});
      }
      // A full turn of grad_S k_i around the loop encloses a critical point of k_i.
      std::vector<double> angles(L);
      for (std::size_t q = 0; q < L; ++q) {
        const Vec3 g = curvature_gradient(samples[loop[q]].m, curvature);
        angles[q] = std::atan2(dot(g, e2), dot(g, e1));
      }
      const LoopTurning turn = loop_turning(angles, 2 * M_PI);
      const double turning = turn.total;
      const bool ambiguous = turn.largest_step > 0.4 * (2 * M_PI);
      // A critical point on or next to the loop splits its turn between neighbouring loops, or
      // makes one step's turn ambiguous: a low threshold catches it; Newton confirms or rejects.
      if ((std::abs(turning) > 0.4 * M_PI || ambiguous) && !any_umbilic_like) {
        ProjectionResult r = try_project_to_surface(s_, centroid);
        if (r.point) {
          auto p =
              locate_critical_point(s_, *r.point, curvature, 2 * cell_diagonal, newton_tolerance);
          if (p) out_->critical_points.push_back({curvature, *p});
        }
      }
    }
    // A half turn of the t1 line field around the loop encloses an umbilic.
    if (!any_umbilic_like) {
      std::vector<double> angles(L);
      for (std::size_t q = 0; q < L; ++q) {
        const Vec3 t = samples[loop[q]].m.t1;
        angles[q] = std::atan2(dot(t, e2), dot(t, e1));
      }
      const LoopTurning turn = loop_turning(angles, M_PI);
      const double turning = turn.total;
      const bool ambiguous = turn.largest_step > 0.4 * M_PI;
      if (std::abs(turning) > 0.2 * M_PI || ambiguous) {  // low for the same reason as above
        ProjectionResult r = try_project_to_surface(s_, centroid);
        if (r.point) {
          auto p = locate_umbilic(s_, *r.point, 2 * cell_diagonal, newton_tolerance);
          if (p) out_->umbilics.push_back(*p);
        }
      }
    }
  }

 private:
  const Surface& s_;
  const SeedOptions& o_;
  UnitResult* out_ = nullptr;
};

// A cell cut into more sub-cells than a unit takes, or cut down to the surface's extent: z layers
// of it, sampled on their own.
struct LayerUnit {
  std::size_t slot;
  Box box;
  Index3 sub;
  int k0, k1;
};

// Whole cells of one size next to each other, up to SeedOptions::block_cells along each axis,
// sampled on one lattice: the surface samples on the edges they share (every crossed edge is
// shared by the four cells around it) are computed once. The lattice's planes are the cells' own,
// so the samples, loops and seeds are those of each cell on its own, in the same order.
struct BlockCell {
  std::size_t slot;
  Index3 lo, hi;  // its sub-cells in the block's lattice
};
struct BlockUnit {
  SeedLattice lattice;
  std::vector<BlockCell> cells;  // in retained order
};

constexpr int kSubCellsPerUnit = 4096;
// Cells cut into more sub-cells than this are sampled on their own (a block's lattice, its
// vertex values and edge samples stay small: at most about 18,000 vertices).
constexpr int kMaxBlockSubCells = 27;

// Blocks along one axis: runs of up to `run` cells, cut where a cell's upper plane as
// append_cell_planes computes it (lo + (hi - lo)) is not exactly its neighbour's lower one.
struct AxisBlocks {
  std::vector<double> lo, hi;     // of each cell along the axis
  std::vector<int> block, start;  // block of each cell; first cell of each block
};

AxisBlocks axis_blocks(const BSplineField& f, int axis, int cells, int run) {
  AxisBlocks out;
  for (int c = 0; c < cells; ++c) {
    Index3 index{0, 0, 0};
    index[axis] = c;
    const Box box = f.cell_box(index);
    out.lo.push_back(box.lo[axis]);
    out.hi.push_back(box.hi[axis]);
  }
  for (int c = 0; c < cells; ++c) {
    const bool joined = c > 0 && c - out.start.back() < run &&
                        out.lo[c - 1] + (out.hi[c - 1] - out.lo[c - 1]) == out.lo[c];
    if (!joined) out.start.push_back(c);
    out.block.push_back(static_cast<int>(out.start.size()) - 1);
  }
  out.start.push_back(cells);
  return out;
}

}  // namespace

SeedSet find_seeds(const Surface& s, const SurfaceCells& cells, const SeedOptions& options,
                   const RunControl& control) {
  const BSplineField& f = *s.field;
  Index3 count{0, 0, 0};
  for (const Index3& cell : cells.retained)
    for (int a = 0; a < 3; ++a) count[a] = std::max(count[a], cell[a] + 1);
  AxisBlocks axes[3];
  for (int a = 0; a < 3; ++a)
    axes[a] = axis_blocks(f, a, count[a], std::max(1, options.block_cells));

  std::vector<LayerUnit> layers;
  std::vector<BlockUnit> blocks;
  std::map<std::array<int, 6>, std::size_t> block_of;  // (block along x, y, z; sub) -> blocks
  std::size_t slots = 0;
  for (const Index3& cell : cells.retained) {
    // The cell, cut down to the surface's extent (widened by a spacing so that the lattice's
    // outer planes stay off the surface): a polynomial's single cell can be far larger.
    const Box whole = f.cell_box(cell);
    Box box = whole;
    Index3 sub;
    bool empty = false, cut = false;
    for (int a = 0; a < 3; ++a) {
      if (options.extent) {
        box.lo[a] = std::max(box.lo[a], options.extent->lo[a] - options.spacing);
        box.hi[a] = std::min(box.hi[a], options.extent->hi[a] + options.spacing);
        empty = empty || !(box.lo[a] < box.hi[a]);
        cut = cut || box.lo[a] != whole.lo[a] || box.hi[a] != whole.hi[a];
      }
      sub[a] = std::max(1, static_cast<int>(std::ceil(box.size()[a] / options.spacing - 1e-9)));
    }
    if (empty) continue;
    const int layers_per_unit = std::max(1, kSubCellsPerUnit / std::max(1, sub[0] * sub[1]));
    if (cut || layers_per_unit < sub[2] || sub[0] * sub[1] * sub[2] > kMaxBlockSubCells) {
      for (int k0 = 0; k0 < sub[2]; k0 += layers_per_unit)
        layers.push_back({slots++, box, sub, k0, std::min(sub[2], k0 + layers_per_unit)});
      continue;
    }
    const std::array<int, 6> key{axes[0].block[cell[0]],
                                 axes[1].block[cell[1]],
                                 axes[2].block[cell[2]],
                                 sub[0],
                                 sub[1],
                                 sub[2]};
    auto [it, added] = block_of.emplace(key, blocks.size());
    if (added) {
      BlockUnit block;
      for (int a = 0; a < 3; ++a) {
        const AxisBlocks& ax = axes[a];
        const int first = ax.start[key[a]], last = ax.start[key[a] + 1];
        for (int c = first; c < last; ++c)  // the next cell gives the shared plane
          append_cell_planes(block.lattice.planes[a], ax.lo[c], ax.hi[c], sub[a], 0,
                             c + 1 < last ? sub[a] - 1 : sub[a], a);
      }
      blocks.push_back(std::move(block));
    }
    BlockCell bc{slots++, {}, {}};
    for (int a = 0; a < 3; ++a) {
      bc.lo[a] = (cell[a] - axes[a].start[key[a]]) * sub[a];
      bc.hi[a] = bc.lo[a] + sub[a];
    }
    blocks[it->second].cells.push_back(bc);
  }

  std::vector<UnitResult> results(slots);
  tbb::parallel_for(std::size_t{0}, layers.size() + blocks.size(), [&](std::size_t u) {
    UnitSeeds detect(s, options);
    const MakeSample make_sample = [&](Vec3 p) { return detect.make_sample(p); };
    const OnLoop on_loop = [&](const std::vector<LoopSample>& samples, const std::vector<int>& loop,
                               double diagonal) { detect.on_loop(samples, loop, diagonal); };
    if (u < layers.size()) {
      const LayerUnit& unit = layers[u];
      detect.into(results[unit.slot]);
      SurfaceLoops loops(s, cell_lattice(unit.box, unit.sub, unit.k0, unit.k1), make_sample,
                         on_loop);
      results[unit.slot].sub_cells +=
          loops.visit({0, 0, 0}, {unit.sub[0], unit.sub[1], unit.k1 - unit.k0}, control);
      return;
    }
    const BlockUnit& block = blocks[u - layers.size()];
    SurfaceLoops loops(s, block.lattice, make_sample, on_loop);
    for (const BlockCell& cell : block.cells) {
      detect.into(results[cell.slot]);
      results[cell.slot].sub_cells += loops.visit(cell.lo, cell.hi, control);
    }
  });
  SeedSet out;
  for (UnitResult& r : results) {
    out.crossings.insert(out.crossings.end(), r.crossings.begin(), r.crossings.end());
    out.critical_points.insert(out.critical_points.end(), r.critical_points.begin(),
                               r.critical_points.end());
    out.umbilics.insert(out.umbilics.end(), r.umbilics.begin(), r.umbilics.end());
    out.sub_cells += r.sub_cells;
    out.surface_samples += r.surface_samples;
    out.zero_gradient_samples += r.zero_gradient_samples;
    out.umbilic_like_samples += r.umbilic_like_samples;
    out.flat_samples += r.flat_samples;
    out.noise_umbilic_samples += r.noise_umbilic_samples;
    for (int c = 0; c < 2; ++c) out.ridge_everywhere[c] += r.ridge_everywhere[c];
  }
  return out;
}

}  // namespace ridges
