// How far a direction turns around a closed loop on the surface: the winding that tells an
// umbilic (a half turn of the t1 line field) or a critical point of k_i (a full turn of
// grad_S k_i) inside the loop. Seeds and umbilic classification both use it.
#pragma once

#include <cmath>
#include <vector>

namespace ridges {

// An angle difference wrapped into (-period/2, period/2]: 2 pi for vectors, pi for line fields.
inline double wrap_angle(double d, double period) {
  d = std::fmod(d, period);
  if (d > period / 2) d -= period;
  if (d <= -period / 2) d += period;
  return d;
}

struct LoopTurning {
  double total = 0;         // sum of the wrapped steps, the last one back to the first sample
  double largest_step = 0;  // the largest |step|: near period / 2 the sum is ambiguous
};

// `angles`: the direction's angle in one tangent frame at each loop sample, in loop order.
inline LoopTurning loop_turning(const std::vector<double>& angles, double period) {
  LoopTurning t;
  const std::size_t n = angles.size();
  for (std::size_t q = 0; q < n; ++q) {
    const double d = wrap_angle(angles[(q + 1) % n] - angles[q], period);
    t.largest_step = std::max(t.largest_step, std::abs(d));
    t.total += d;
  }
  return t;
}

}  // namespace ridges
