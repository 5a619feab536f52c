#include "ridges/extract/world_transform.hpp"

namespace ridges {

void to_world(ExtractionResult& result, const Similarity& w) {
  if (w.is_identity()) return;
  for (Ridge& r : result.ridges)
    for (Vec3& p : r.points) p = w.apply(p);
  for (Umbilic& u : result.umbilics) u.position = w.apply(u.position);
}

Vec3 to_field(const Similarity& w, Vec3 p) {
  const Vec3 d = p - w.t;
  return {w.R[0][0] * d.x + w.R[1][0] * d.y + w.R[2][0] * d.z,
          w.R[0][1] * d.x + w.R[1][1] * d.y + w.R[2][1] * d.z,
          w.R[0][2] * d.x + w.R[1][2] * d.y + w.R[2][2] * d.z};
}

}  // namespace ridges
