// Meshes and point clouds as surfaces: a B-spline field fitted to them (fitted_field.hpp), or,
// where they have no inside, a distance field (OpenVDB mesh-to-volume, or particles to a level
// set) sampled at a resolution, smoothed, whose isosurface approximates the input.
#pragma once

#include <vector>

#include "ridges/readers/load_source.hpp"
#include "ridges/readers/mesh_files.hpp"
#include "ridges/run_control.hpp"

namespace ridges {

// A field fitted to the mesh (interior below, iso 0); open or non-manifold meshes are closed by
// their generalised winding number first (fit/winding_number.hpp), with a notice. Only an open
// mesh whose triangles are wound against each other gives an unsigned distance with the
// isovalue offset by (1 + passes) voxels, and a notice. Throws for an empty mesh, NaN vertices, bad
// indices, or a resolution whose memory estimate exceeds the machine's; ridges::Cancelled through
// `control`.
LoadedSource mesh_to_surface(const TriangleMesh& mesh, const SourceSpec& spec,
                             const RunControl& control = {});
// Closed clouds: the field fitted to the points and their quadric patches (fit/point_samples.hpp)
// at a scale from the point spacing, as for meshes; open clouds (enclosing nothing), or with
// --smoothing or --resolution: a union of spheres of twice the mean point spacing.
LoadedSource points_to_surface(const std::vector<Vec3>& points, const SourceSpec& spec,
                               const RunControl& control = {});

}  // namespace ridges
