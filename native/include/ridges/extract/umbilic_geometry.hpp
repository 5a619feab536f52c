// One umbilic (k1 = k2) at a time: Newton location, index, kind, and where its ridges leave it.
// The umbilic stage (umbilics.hpp) runs these over every candidate.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "ridges/extract/extraction_result.hpp"
#include "ridges/surface/surface.hpp"

namespace ridges {

// Newton's method on the trace-free second fundamental form D = (S11 - S22, 2 S12), which
// vanishes exactly at umbilics. In the principal frame D = (k1 - k2, 0) and, to first order,
// dD/dx = (b0 - b2, 2 b1), dD/dy = (b1 - b3, 2 b2). Returns the umbilic if the iteration
// converges (step below `tolerance`) within `max_travel` of the start.
std::optional<Vec3> locate_umbilic(const Surface& s, Vec3 start, double max_travel,
                                   double tolerance);

// How isolated an umbilic of Monge cubic b is: s_min / s_max of the Jacobian of D / 2 above,
// J = [[b0 - b2, b1 - b3], [2 b1, 2 b2]] / 2, whose determinant's sign is the index's. 1 where
// k1 - k2 grows alike in every direction (an ellipsoid's, exactly; 0.97 on a meshed one's fit),
// 0 where it does not grow
// along a line of umbilics: a surface of revolution has one where its meridian's curvature
// passes its parallel's (a fitted cylinder's rim: 0.004-0.02, and 32 beads strung along it).
double umbilic_isolation(const std::array<double, 4>& b);

// Index from the turning of t1 on a small loop of radius `radius`, the kind from the index and
// the number of directions where the principal direction is radial, and the ridge count from
// the discriminant of the cubic (DESIGN.md section 4).
Umbilic classify_umbilic(const Surface& s, Vec3 position, double radius);

// Where the ridges through an umbilic cross a small circle of radius `radius` around it: sign
// changes of phi_i along the circle with t_i carried continuously (the index 1/2 of the line
// field makes phi_i change sign an odd number of times: once per ridge). Each crossing is a seed
// whose ridge leaves the umbilic outward.
struct UmbilicRay {
  Curvature curvature;
  Vec3 point;   // on the surface, near the ridge
  Vec3 orient;  // t_i there, for a consistent phi sign
};
std::vector<UmbilicRay> umbilic_rays(const Surface& s, Vec3 position, double radius);

}  // namespace ridges
