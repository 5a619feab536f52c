// Surfaces where seeds are noise: umbilic everywhere (spheres), or a ridge everywhere (tori and
// every surface of revolution). Judged from the seed samples; nothing is traced from them.
#pragma once

#include <string>
#include <vector>

#include "ridges/extract/seeds.hpp"

namespace ridges {

struct GenericityCheck {
  bool non_generic = false;
  bool trace[2] = {true, true};  // max, min: still worth tracing
  std::vector<std::string> notes;
};

// `wanted`: the curvatures the user asked for (max, min).
GenericityCheck check_genericity(const SeedSet& seeds, const bool wanted[2]);

}  // namespace ridges
