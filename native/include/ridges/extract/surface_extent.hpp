// The box the surface occupies, which can be much smaller than the field's domain (a polynomial
// drawn in a box 100 times its size). Automatic lengths (seed spacing, steps) follow it: taken
// from the domain, the seed sampling of such a box steps over the whole surface.
#pragma once

#include "ridges/box.hpp"
#include "ridges/extract/surface_cells.hpp"

namespace ridges {

struct SurfaceExtentOptions {
  // Bezier sub-boxes kept at the finest level: the extent is exact to one of them.
  int max_boxes = 4096;
  int max_levels = 12;  // halvings of a cell per axis
};

// Automatic lengths (extract_ridges.cpp) take the smaller of the domain's diagonal and this many
// times the extent's: a surface that fills its box keeps the domain's, and so do meshes, whose
// field's box pads the mesh by 15 knots a side (at 1.5 the screwdriver's seeds and steps moved:
// 331 ridges instead of 306). Subdivision stops once the extent is sure to stay above the
// domain's diagonal / this.
constexpr double kExtentSizeFactor = 3;

// A box that contains every point of the surface in the retained cells: the union of the Bezier
// sub-boxes (cells halved per axis by de Casteljau, those whose coefficients straddle the
// isovalue kept) at the finest level that keeps at most max_boxes of them, or at the level from
// which it cannot matter. Many retained cells (meshes, volumes): their union, no subdivision.
Box surface_extent(const Surface& s, const SurfaceCells& cells,
                   const SurfaceExtentOptions& options = {});

// The size automatic lengths follow: min(domain diagonal, kExtentSizeFactor x extent diagonal).
double automatic_size(const Box& domain, const Box& extent);

}  // namespace ridges
