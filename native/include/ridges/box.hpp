// An axis-aligned box: the domain of a field.
#pragma once

#include "ridges/vec3.hpp"

namespace ridges {

struct Box {
  Vec3 lo, hi;

  Vec3 size() const { return hi - lo; }
  double diagonal() const { return norm(hi - lo); }
  // True when p lies in the box widened by `slack` on every side.
  bool contains(Vec3 p, double slack = 0.0) const {
    for (int a = 0; a < 3; ++a)
      if (!(p[a] >= lo[a] - slack && p[a] <= hi[a] + slack)) return false;
    return true;
  }
};

// Throws ridges::Error unless every side of the box is finite and positive.
void validate_box(const Box& box);

}  // namespace ridges
