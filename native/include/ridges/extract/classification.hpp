// The classification stage: each traced ridge point gets its type (DESIGN.md section 2: crest,
// elliptic or hyperbolic, from P and the two curvatures) and each ridge its measures (length,
// strength, sharpness of DESIGN.md section 6).
#pragma once

#include <vector>

#include "ridges/extract/extraction_result.hpp"

namespace ridges {

// The class of a ridge point of curvature k (the other one k_other) with P = P1 or P2.
PointClass classify_point(double k, double k_other, double P);

// Input: ridges with points, k1, k2 and P per point (as traced). Fills point_class, length,
// strength and sharpness (times diagonal^2, scale-free). Umbilic points (k1 == k2) take the class
// and sharpness density of their neighbour along the ridge.
void classify_ridges(std::vector<Ridge>& ridges, double diagonal);

}  // namespace ridges
