// Turning an OpenVDB scalar grid into a B-spline surface source (shared by VDB files, meshes and
// point clouds). Internal to the I/O layer.
#pragma once

#include <openvdb/openvdb.h>

#include "ridges/readers/load_source.hpp"

namespace ridges {

// Grid values become the coefficients, in place; the grid's linear transform (rotation, per-axis
// scale, translation) becomes knot spacing plus world_from_field. Throws ridges::Error for a
// non-linear or sheared transform or an empty grid.
//
// A feature scale above 0 smooths the values first, as for voxel volumes (scale_blur,
// volume_noise.hpp), where the grid is copied dense; `blur` gets the Gaussian applied (voxels
// per axis; 0 where none: the B-spline is smooth enough, or the grid is too sparse to copy, and
// a notice says so).
template <typename GridT>
LoadedSource vdb_grid_source(typename GridT::ConstPtr grid, int degree, double feature_scale = 0,
                             Vec3* blur = nullptr);

extern template LoadedSource vdb_grid_source<openvdb::FloatGrid>(openvdb::FloatGrid::ConstPtr, int,
                                                                 double, Vec3*);
extern template LoadedSource vdb_grid_source<openvdb::DoubleGrid>(openvdb::DoubleGrid::ConstPtr,
                                                                  int, double, Vec3*);

}  // namespace ridges
