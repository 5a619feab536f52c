// The lattice behind the seeds: one work unit of a knot-span cell is cut into sub-cells; where
// the surface crosses a sub-cell, its points on the sub-cell's edges (found once per edge) are
// chained into the loop(s) where the surface crosses the sub-cell's faces. What a loop means
// (ridge crossings, umbilics, critical points) is seeds.cpp's business.
#pragma once

#include <functional>
#include <vector>

#include "ridges/box.hpp"
#include "ridges/run_control.hpp"
#include "ridges/surface/monge_jet.hpp"
#include "ridges/surface/surface.hpp"

namespace ridges {

// A surface point on a lattice edge, with its Monge jet.
struct LoopSample {
  Vec3 p;
  MongeJet m;
  bool valid = false;         // the jet has a usable tangent plane
  bool umbilic_like = false;  // k1 = k2 (or flat): directions there are noise
};

// One work unit: the sub-cells in z layers [k0, k1) of `box`, a knot-span cell or the part of
// one that can hold the surface.
struct SeedUnit {
  Box box;
  Index3 subdivisions;
  int k0, k1;
};

// Called once per lattice edge the surface crosses, with the surface point there.
using MakeSample = std::function<LoopSample(Vec3 p)>;
// Called once per closed loop: the unit's samples, the loop as indices into them, and the
// diagonal of the sub-cell it lies in.
using OnLoop = std::function<void(const std::vector<LoopSample>& samples,
                                  const std::vector<int>& loop, double sub_cell_diagonal)>;

// Samples the unit's lattice and reports its loops; returns the number of sub-cells the surface
// crosses. Throws ridges::Cancelled through `control`.
long long sample_surface_loops(const Surface& s, const SeedUnit& unit,
                               const MakeSample& make_sample, const OnLoop& on_loop,
                               const RunControl& control);

}  // namespace ridges
