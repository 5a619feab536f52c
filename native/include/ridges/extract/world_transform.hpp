// Results are computed in field coordinates; sources such as rotated VDB grids or oblique scans
// place them in the world by a rigid motion. Curvatures are unchanged by it.
#pragma once

#include "ridges/extract/ridge_types.hpp"
#include "ridges/similarity.hpp"

namespace ridges {

void to_world(ExtractionResult& result, const Similarity& world_from_field);

// The inverse motion, for points given in world coordinates.
Vec3 to_field(const Similarity& world_from_field, Vec3 world);

}  // namespace ridges
