// A uniform hash grid of points, for "which points lie within r of p?" with r at most the cell
// size: umbilics near a ridge step, near a seed, or found twice; a point cloud's spacing.
// Replaces scans over every point (noisy scans have tens of thousands of umbilics, and every
// traced step asks).
#pragma once

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "ridges/vec3.hpp"

namespace ridges {

// The hash of an integer grid cell, for every uniform hash grid here (points and segments).
// Distinct cells may share a key; lookups filter by distance, so that only costs time.
inline std::int64_t spatial_hash_key(std::int64_t i, std::int64_t j, std::int64_t k) {
  return (i * 73856093) ^ (j * 19349663) ^ (k * 83492791);
}

class PointGrid {
 public:
  explicit PointGrid(double cell_size) : cell_(cell_size) {}

  void add(Vec3 p, int id) { cells_[key(cell_of(p))].push_back({p, id}); }

  // Calls f(id, position) for every point within `radius` (<= the cell size) of p.
  template <typename F>
  void for_each_within(Vec3 p, double radius, F&& f) const {
    for_each_near(p, [&](int id, Vec3 q) {
      if (norm(q - p) < radius) f(id, q);
    });
  }
  // Calls f(id, position) for every point in p's cell and the 26 around it (and any that share
  // their keys), at whatever distance.
  template <typename F>
  void for_each_near(Vec3 p, F&& f) const {
    const Cell c = cell_of(p);
    for (std::int64_t i = c.i - 1; i <= c.i + 1; ++i)
      for (std::int64_t j = c.j - 1; j <= c.j + 1; ++j)
        for (std::int64_t k = c.k - 1; k <= c.k + 1; ++k) {
          const auto it = cells_.find(key({i, j, k}));
          if (it == cells_.end()) continue;
          for (const Entry& e : it->second) f(e.id, e.p);
        }
  }

 private:
  struct Cell {
    std::int64_t i, j, k;
  };
  struct Entry {
    Vec3 p;
    int id;
  };
  Cell cell_of(Vec3 p) const {
    return {static_cast<std::int64_t>(std::floor(p.x / cell_)),
            static_cast<std::int64_t>(std::floor(p.y / cell_)),
            static_cast<std::int64_t>(std::floor(p.z / cell_))};
  }
  static std::int64_t key(Cell c) { return spatial_hash_key(c.i, c.j, c.k); }

  double cell_;
  std::unordered_map<std::int64_t, std::vector<Entry>> cells_;
};

}  // namespace ridges
