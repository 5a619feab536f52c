// Where results go in the world, applied here and nowhere else: a source's own frame (a VDB
// transform or a scan's orientation: the rigid motion world_from_field), then an optional
// placement by the caller (a Blender object's matrix_world). A mesh's placement moves its
// vertices before the distance field is made (a non-uniform scale changes the shape); any other
// source is extracted in its own frame and the result is placed afterwards.
#pragma once

#include <optional>
#include <string>

#include "ridges/extract/extraction_result.hpp"
#include "ridges/meshing/isosurface_mesh.hpp"
#include "ridges/readers/mesh_files.hpp"
#include "ridges/rigid_motion.hpp"

namespace ridges {

// x -> A x + t, as the 4x4 row-major matrix of a C caller (the last row is 0 0 0 1).
struct Placement {
  double m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  static Placement from_rows(const double rows[16]);
  Vec3 apply(Vec3 p) const;
  // s when A = s Q with Q orthogonal (a similarity), else empty.
  std::optional<double> uniform_scale() const;
};

// Throws ridges::Error unless every entry is finite and A is invertible.
void validate_placement(const Placement& p);

TriangleMesh placed_mesh(const TriangleMesh& mesh, const Placement& p);

// From field coordinates to the world: ridges, umbilics and the optional isosurface move by
// world_from_field, then by `after`. A uniformly scaled placement scales curvatures and lengths
// with it; a non-uniform one moves the points only and returns a notice saying so.
std::optional<std::string> to_world(ExtractionResult& result, SurfaceMesh* surface,
                                    const RigidMotion& world_from_field,
                                    const std::optional<Placement>& after);

// The inverse of world_from_field, for points given in world coordinates.
Vec3 to_field(const RigidMotion& world_from_field, Vec3 world);

}  // namespace ridges
