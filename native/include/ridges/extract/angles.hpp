// Angle differences wrapped into (-period/2, period/2]: 2 pi for vectors, pi for line fields.
#pragma once

#include <cmath>

namespace ridges {

inline double wrap_angle(double d, double period) {
  d = std::fmod(d, period);
  if (d > period / 2) d -= period;
  if (d <= -period / 2) d += period;
  return d;
}

}  // namespace ridges
