// The knot-span cells that can hold the surface: those whose Bezier coefficients (which bound f on
// the cell) straddle the isovalue. The paper's first optimisation; for real data it keeps a few
// percent of the cells.
#pragma once

#include <vector>

#include "ridges/run_control.hpp"
#include "ridges/surface/surface.hpp"

namespace ridges {

struct SurfaceCells {
  std::vector<Index3> retained;         // in z, y, x order
  long long total = 0;                  // all knot-span cells of the field
  long long examined = 0;               // those looked at: all, or a sparse store's candidates
  double field_min = 0, field_max = 0;  // bounds of f over the whole domain
};

// Throws ridges::Error ("no surface at this isovalue") when no cell holds the surface, and for a
// constant field.
SurfaceCells find_surface_cells(const Surface& s, const RunControl& control);

}  // namespace ridges
