#include "ridges/extract/non_generic.hpp"

#include <algorithm>

namespace ridges {

GenericityCheck check_genericity(const SeedSet& seeds, const bool wanted[2]) {
  GenericityCheck g;
  const double samples = std::max<long long>(1, seeds.surface_samples);
  g.trace[0] = wanted[0];
  g.trace[1] = wanted[1];
  if (seeds.umbilic_like_samples > 0.5 * samples) {
    g.non_generic = true;
    g.notes.push_back("non-generic surface: k1 = k2 on most of it (umbilic everywhere)");
    g.trace[0] = g.trace[1] = false;
  }
  for (int c = 0; c < 2; ++c)
    if (seeds.ridge_everywhere[c] > 0.5 * samples && !g.non_generic) {
      g.non_generic = true;
      g.notes.push_back(std::string("non-generic surface: phi") + (c == 0 ? "1" : "2") +
                        " = 0 on most of it (every point lies on a " + (c == 0 ? "max" : "min") +
                        " ridge)");
    }
  for (int c = 0; c < 2; ++c)
    if (seeds.ridge_everywhere[c] > 0.5 * samples) g.trace[c] = false;
  return g;
}

}  // namespace ridges
