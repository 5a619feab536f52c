// The lattice behind the seeds: knot-span cells are cut into sub-cells; where the surface crosses
// a sub-cell, its points on the sub-cell's edges (found once per edge) are chained into the
// loop(s) where the surface crosses the sub-cell's faces. What a loop means
// (ridge crossings, umbilics, critical points) is seeds.cpp's business.
#pragma once

#include <functional>
#include <unordered_map>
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

// A rectilinear lattice: vertex (i, j, k) is (planes[0][i], planes[1][j], planes[2][k]).
struct SeedLattice {
  std::vector<double> planes[3];
};

// The planes that cut `box` into `subdivisions` sub-cells along each axis, z planes from k0 to k1
// only. Interior planes are jittered by up to 15 % of a sub-cell, so that the symmetry planes of a
// symmetric box (where ridges and umbilics like to sit) are not sampling planes.
SeedLattice cell_lattice(const Box& box, const Index3& subdivisions, int k0, int k1);
// The same along one axis: planes first..last of the n that cut [lo, hi], appended (a block of
// cells strings its cells' planes together).
void append_cell_planes(std::vector<double>& planes, double lo, double hi, int n, int first,
                        int last, int axis);

// Called once per lattice edge the surface crosses, with the surface point there.
using MakeSample = std::function<LoopSample(Vec3 p)>;
// Called once per closed loop: the samples, the loop as indices into them, and the diagonal of
// the sub-cell it lies in.
using OnLoop = std::function<void(const std::vector<LoopSample>& samples,
                                  const std::vector<int>& loop, double sub_cell_diagonal)>;

// Samples a lattice and reports its loops. Vertex values and edge samples are computed once,
// when first needed, however many sub-cells share them.
class SurfaceLoops {
 public:
  SurfaceLoops(const Surface& s, SeedLattice lattice, const MakeSample& make_sample,
               const OnLoop& on_loop);
  // Visits the sub-cells [lo, hi) in z, y, x order; returns how many the surface crosses.
  // Throws ridges::Cancelled through `control`.
  long long visit(const Index3& lo, const Index3& hi, const RunControl& control);

 private:
  std::size_t index(int i, int j, int k) const;
  Vec3 vertex(int i, int j, int k) const;
  double value(int i, int j, int k);
  int edge_sample(int i, int j, int k, int axis);
  bool sub_cell(int i, int j, int k);

  const Surface& s_;
  SeedLattice lattice_;
  const MakeSample& make_sample_;
  const OnLoop& on_loop_;
  Index3 n_;                    // vertices along each axis
  std::vector<double> values_;  // f - iso at the vertices; NaN: not computed yet
  std::vector<LoopSample> samples_;
  std::unordered_map<std::size_t, int> edge_samples_;
};

}  // namespace ridges
