#include "ridges/box.hpp"

#include <cmath>

#include "ridges/error.hpp"

namespace ridges {

void validate_box(const Box& box) {
  static const char* const axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(box.lo[a]) || !std::isfinite(box.hi[a]))
      throw Error(std::string("box bounds along ") + axes[a] + " are not finite");
    if (!(box.hi[a] > box.lo[a]))
      throw Error(std::string("box has zero or negative size along ") + axes[a] + " (" +
                  std::to_string(box.lo[a]) + " .. " + std::to_string(box.hi[a]) + ")");
  }
}

}  // namespace ridges
