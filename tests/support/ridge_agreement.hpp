// How far two ridge sets of the same surface agree (issue 11's rotation-invariance measure): the
// share of each one's ridge length, per curvature, within `tolerance` of a ridge of the same
// curvature in the other. Segments are measured at their midpoints against the other's segments
// (points of a ridge can be far apart), through a hash grid of cell size `tolerance`.
#pragma once

#include <algorithm>
#include <functional>

#include "ridges/extract/extraction_result.hpp"
#include "ridges/extract/segment_index.hpp"

namespace ridges::test {

struct RidgeAgreement {
  // [curvature: 0 max, 1 min][direction: 0 the share of a near b, 1 of b near a]; 1 when the
  // measured set has no ridge of that curvature at all.
  double share[2][2] = {{1, 1}, {1, 1}};
  double length[2][2] = {{0, 0}, {0, 0}};
  double worst() const { return std::min({share[0][0], share[0][1], share[1][0], share[1][1]}); }
};

// Only the segments whose midpoints `where` accepts are measured (both ways).
inline RidgeAgreement agreement(const ExtractionResult& a, const ExtractionResult& b,
                                double tolerance,
                                const std::function<bool(Vec3)>& where = nullptr) {
  RidgeAgreement out;
  for (int k = 0; k < 2; ++k) {
    const Curvature curvature = k == 0 ? Curvature::Max : Curvature::Min;
    const ExtractionResult* sets[2] = {&a, &b};
    for (int d = 0; d < 2; ++d) {
      const ExtractionResult& measured = *sets[d];
      const ExtractionResult& other = *sets[1 - d];
      SegmentIndex index(tolerance);
      int id = 0;
      for (const Ridge& r : other.ridges)
        if (r.curvature == curvature) index.add_polyline(r.points, id++);
      double total = 0, near = 0;
      for (const Ridge& r : measured.ridges) {
        if (r.curvature != curvature) continue;
        for (std::size_t i = 0; i + 1 < r.points.size(); ++i) {
          const Vec3 mid = 0.5 * (r.points[i] + r.points[i + 1]);
          if (where && !where(mid)) continue;
          const double len = norm(r.points[i + 1] - r.points[i]);
          total += len;
          if (index.distance(mid, tolerance) < tolerance) near += len;
        }
      }
      out.length[k][d] = total;
      out.share[k][d] = total > 0 ? near / total : 1.0;
    }
  }
  return out;
}

}  // namespace ridges::test
