// The surface S = { f = iso } of a field, with the side the user calls inside.
#pragma once

#include <memory>

#include "ridges/field/bspline_field.hpp"

namespace ridges {

// Which side of the isovalue is the interior: Below means f < iso (distance fields, polynomials),
// Above means f > iso (densities). The surface normal points toward the interior.
enum class Interior { Below, Above };

// +1 when the interior normal is along grad f, -1 when it is against it.
constexpr double interior_sign(Interior side) {
  return side == Interior::Above ? 1.0 : -1.0;
}

struct Surface {
  std::shared_ptr<const BSplineField> field;
  double iso = 0.0;
  Interior interior = Interior::Below;
};

}  // namespace ridges
