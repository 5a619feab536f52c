// Distance fields of triangles and sphere unions have creases at voxel scale (facet edges,
// sphere seams) that the B-spline keeps as curvature noise: hundreds of spurious ridges and
// umbilics. A few Gaussian passes of one voxel remove them; the surface moves by well under a
// voxel (a meshed ellipsoid at 128 voxels: 5834 ridges unsmoothed, 271 after one pass, umbilics
// within 0.005 of the closed form).
#pragma once

#include <openvdb/openvdb.h>

#include "ridges/readers/load_source.hpp"
#include "ridges/readers/source_defaults.hpp"
#include "ridges/run_control.hpp"

namespace ridges {

// The user's passes, or the kind's default when the spec says -1 (automatic).
int smoothing_passes(const SourceSpec& spec, SourceKind kind);

// Signed or unsigned distances alike, `passes` Gaussian passes of `width` voxels. Checks the
// control first, since the conversion before it returns a partial grid when interrupted.
void smooth_distance(openvdb::FloatGrid& grid, int passes, int width, const RunControl& control);

}  // namespace ridges
