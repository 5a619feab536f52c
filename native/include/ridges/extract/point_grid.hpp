// A uniform hash grid of points, for "which points lie within r of p?" with r at most the cell
// size: umbilics near a ridge step, near a seed, or found twice. Replaces scans over every
// umbilic (noisy scans have tens of thousands, and every traced step asks).
#pragma once

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "ridges/vec3.hpp"

namespace ridges {

class PointGrid {
 public:
  explicit PointGrid(double cell_size) : cell_(cell_size) {}

  void add(Vec3 p, int id) { cells_[key(cell_of(p))].push_back({p, id}); }

  // Calls f(id, position) for every point within `radius` (<= the cell size) of p.
  template <typename F>
  void for_each_within(Vec3 p, double radius, F&& f) const {
    const Cell c = cell_of(p);
    for (std::int64_t i = c.i - 1; i <= c.i + 1; ++i)
      for (std::int64_t j = c.j - 1; j <= c.j + 1; ++j)
        for (std::int64_t k = c.k - 1; k <= c.k + 1; ++k) {
          const auto it = cells_.find(key({i, j, k}));
          if (it == cells_.end()) continue;
          for (const Entry& e : it->second)
            if (norm(e.p - p) < radius) f(e.id, e.p);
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
  // Distinct cells may share a key; for_each_within filters by distance, so that only costs time.
  static std::int64_t key(Cell c) { return (c.i * 73856093) ^ (c.j * 19349663) ^ (c.k * 83492791); }

  double cell_;
  std::unordered_map<std::int64_t, std::vector<Entry>> cells_;
};

}  // namespace ridges
