// The local differential geometry at given points: each is projected onto the surface and its
// Monge jet evaluated (`ridges probe` and ridges_probe_polynomial).
#pragma once

#include <vector>

#include "ridges/readers/load_source.hpp"
#include "ridges/surface/monge_jet.hpp"

namespace ridges {

struct ProbeSample {
  Vec3 position;        // on the surface, world coordinates
  MongeJet jet;         // k1, k2, phi, P, b, c (frame-independent values)
  Vec3 normal, t1, t2;  // world directions
};

// `points` in the source's world coordinates. Throws ridges::Error("point N: why", N from 1)
// for the first point that does not project onto the surface.
std::vector<ProbeSample> probe_points(const LoadedSource& source, const std::vector<Vec3>& points);

}  // namespace ridges
