// The frame a mesh's field is fitted in, taken from the mesh itself so that the field (and with
// it every ridge) turns and moves with the mesh: a B-spline on a uniform knot grid is not
// rotation invariant (at three knots per feature a rotated screwdriver gave 60 % more ridges,
// only 51-72 % of them on the unrotated ones), and a grid anchored at the world's origin is not
// translation invariant either.
//
// The axes are those along which the mesh's unit normals lie most (the maximum over rotations
// of sum_f area_f sum_i (axis_i . n_f)^4): a modelled part's flat faces and cylinders line up
// with the knots, which is where a tensor-product grid represents them best (a cube gives its
// face normals, a meshed ellipsoid its own axes); the origin is the surface's centroid. The
// knot lattice h Z^3 around it is the same under the 24 turns that permute the axes, so the
// maximum need only be found up to them.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ridges/fit/spline_fit.hpp"
#include "ridges/rigid_motion.hpp"
#include "ridges/vec3.hpp"

namespace ridges {

struct MeshFrame {
  RigidMotion world_from_frame;  // R's columns are the axes, t the centroid
  // sum_i (axis_i . n)^4, area-weighted mean over the surface, at the axes: 1 when every normal
  // lies along an axis (a box), 0.6 for normals spread evenly (a sphere: any axes do).
  double alignment = 0;
};

// Throws ridges::Error when no triangle has area.
MeshFrame mesh_frame(const std::vector<Vec3>& vertices,
                     const std::vector<std::array<std::int32_t, 3>>& triangles);
// The same from oriented or unoriented samples (a point cloud's PCA normals: the objective does
// not see a normal's sign), each weighted by the area it stands for. Throws ridges::Error when
// no sample has a weight and a normal.
MeshFrame surface_frame(const std::vector<FitSample>& samples);

}  // namespace ridges
