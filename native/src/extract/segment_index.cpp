#include "ridges/extract/segment_index.hpp"

#include <algorithm>
#include <cmath>

namespace ridges {

double point_segment_distance(Vec3 p, Vec3 a, Vec3 b) {
  const Vec3 ab = b - a;
  const double len2 = dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return norm(p - (a + t * ab));
}

void SegmentIndex::add_polyline(const std::vector<Vec3>& points, int ridge_id) {
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Vec3 a = points[i], b = points[i + 1];
    const int id = static_cast<int>(segments_.size());
    segments_.push_back({a, b, ridge_id});
    std::int64_t lo[3], hi[3];
    for (int d = 0; d < 3; ++d) {
      lo[d] = static_cast<std::int64_t>(std::floor(std::min(a[d], b[d]) / cell_));
      hi[d] = static_cast<std::int64_t>(std::floor(std::max(a[d], b[d]) / cell_));
    }
    for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
        for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
          cells_[spatial_hash_key(x, y, z)].push_back(id);
  }
}

double SegmentIndex::distance(Vec3 p, double radius, int ignore_from) const {
  double best = radius;
  // Only the cells the ball around p touches (one, mostly, for the tracer's junction radius): a
  // segment within the radius has its bounding box, hence one of its cells, there too.
  std::int64_t lo[3], hi[3];
  for (int d = 0; d < 3; ++d) {
    lo[d] = static_cast<std::int64_t>(std::floor((p[d] - radius) / cell_));
    hi[d] = static_cast<std::int64_t>(std::floor((p[d] + radius) / cell_));
  }
  for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
    for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
      for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
        const auto it = cells_.find(spatial_hash_key(x, y, z));
        if (it == cells_.end()) continue;
        for (const int id : it->second) {
          const Segment& s = segments_[id];
          if (s.ridge >= ignore_from) continue;
          best = std::min(best, point_segment_distance(p, s.a, s.b));
        }
      }
  return best;
}

}  // namespace ridges
