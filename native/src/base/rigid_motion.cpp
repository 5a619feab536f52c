#include "ridges/rigid_motion.hpp"

#include <cmath>

#include "ridges/error.hpp"

namespace ridges {

void split_rotation_scale(const double A[3][3], double R[3][3], Vec3& scale) {
  for (int c = 0; c < 3; ++c) {
    scale[c] = std::sqrt(A[0][c] * A[0][c] + A[1][c] * A[1][c] + A[2][c] * A[2][c]);
    if (!(scale[c] > 0) || !std::isfinite(scale[c]))
      throw Error("the volume's transform is singular or not finite");
    for (int r = 0; r < 3; ++r) R[r][c] = A[r][c] / scale[c];
  }
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) {
      const double d = R[0][a] * R[0][b] + R[1][a] * R[1][b] + R[2][a] * R[2][b];
      if (std::abs(d) > 1e-6)
        throw Error("the volume's transform has shear (axes not orthogonal); it is not supported");
    }
  const double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
                     R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
                     R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
  if (det < 0) {
    // A mirrored grid would need a negative scale, which the field's knot spacing cannot hold.
    throw Error("the volume's transform mirrors space (negative determinant); not supported");
  }
}

}  // namespace ridges
