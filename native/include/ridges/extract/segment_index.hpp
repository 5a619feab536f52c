// A uniform hash grid of polyline segments, for "is this point on an already traced ridge?".
#pragma once

#include <climits>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "ridges/point_grid.hpp"
#include "ridges/vec3.hpp"

namespace ridges {

// Distance from p to the segment [a, b].
double point_segment_distance(Vec3 p, Vec3 a, Vec3 b);

class SegmentIndex {
 public:
  explicit SegmentIndex(double cell_size) : cell_(cell_size) {}

  void add_polyline(const std::vector<Vec3>& points, int ridge_id);
  // Distance from p to the nearest segment whose ridge id is below `ignore_from`, if below
  // `radius`; otherwise a value >= radius.
  double distance(Vec3 p, double radius, int ignore_from = INT_MAX) const;

 private:
  struct Segment {
    Vec3 a, b;
    int ridge;
  };
  double cell_;
  std::vector<Segment> segments_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;  // segment ids per cell
};

}  // namespace ridges
