#include "ridges/extract/non_generic.hpp"

#include <algorithm>

namespace ridges {

GenericityCheck check_genericity(const SeedSet& seeds, const bool wanted[2]) {
  GenericityCheck g;
  const double samples = std::max<long long>(1, seeds.surface_samples);
  g.trace[0] = wanted[0];
  g.trace[1] = wanted[1];
  // Flat parts (a cube's faces) are not evidence of a sphere: the curved rest decides.
  const double curved = std::max<long long>(1, seeds.surface_samples - seeds.flat_samples);
  const bool exact_umbilic = seeds.umbilic_like_samples - seeds.flat_samples > 0.5 * curved;
  if ((exact_umbilic || seeds.noise_umbilic_samples > 0.5 * curved) && curved > 0.05 * samples) {
    g.non_generic = true;
    g.notes.push_back(exact_umbilic
                          ? "non-generic surface: k1 = k2 on most of it (umbilic everywhere)"
                          : "k1 = k2 within the sampling's noise on most of the surface (a "
                            "sphere): no ridges can be told apart at this feature scale");
    g.trace[0] = g.trace[1] = false;
  }
  for (int c = 0; c < 2; ++c)
    if (seeds.ridge_everywhere[c] > 0.5 * samples && !g.non_generic) {
      g.non_generic = true;
      // A plane's phi is 0 because its curvatures are: say that, not that it is all ridge.
      if (seeds.flat_samples > 0.5 * samples)
        g.notes.push_back("the surface is flat on most of it (a plane): it has no ridges there");
      else
        g.notes.push_back(std::string("non-generic surface: phi") + (c == 0 ? "1" : "2") +
                          " = 0 on most of it (every point lies on a " + (c == 0 ? "max" : "min") +
                          " ridge)");
    }
  for (int c = 0; c < 2; ++c)
    if (seeds.ridge_everywhere[c] > 0.5 * samples) g.trace[c] = false;
  return g;
}

}  // namespace ridges
