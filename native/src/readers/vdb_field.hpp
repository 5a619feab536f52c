// Turning an OpenVDB scalar grid into a B-spline surface source (shared by VDB files, meshes and
// point clouds). Internal to the I/O layer.
#pragma once

#include <openvdb/openvdb.h>

#include "ridges/readers/load_source.hpp"

namespace ridges {

// Grid values become the coefficients, in place; the grid's linear transform (rotation, per-axis
// scale, translation) becomes knot spacing plus world_from_field. Throws ridges::Error for a
// non-linear or sheared transform or an empty grid.
template <typename GridT>
LoadedSource vdb_grid_source(typename GridT::ConstPtr grid, int degree);

extern template LoadedSource vdb_grid_source<openvdb::FloatGrid>(openvdb::FloatGrid::ConstPtr, int);
extern template LoadedSource vdb_grid_source<openvdb::DoubleGrid>(openvdb::DoubleGrid::ConstPtr,
                                                                  int);

}  // namespace ridges
