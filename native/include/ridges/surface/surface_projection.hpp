// Moving a point onto the surface f = iso by Newton steps along the gradient.
#pragma once

#include <optional>
#include <string>

#include "ridges/surface/surface.hpp"

namespace ridges {

struct ProjectionOptions {
  int max_iterations = 60;
  // Converged when |f - iso| / |grad f| (a distance) is below tolerance * domain diagonal.
  double tolerance = 1e-14;
  // A projection that travels farther than this fraction of the diagonal has failed.
  double max_travel = 0.25;
};

struct ProjectionResult {
  std::optional<Vec3> point;  // empty on failure
  int iterations = 0;
  std::string failure;  // why, when point is empty
};

// A start outside the domain is first moved to the nearest point of the domain.
ProjectionResult try_project_to_surface(const Surface& surface, Vec3 start,
                                        const ProjectionOptions& options = {});

// Same, but throws ridges::Error with the failure.
Vec3 project_to_surface(const Surface& surface, Vec3 start, const ProjectionOptions& options = {});

}  // namespace ridges
