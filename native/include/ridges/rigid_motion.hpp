// A rigid motion x -> R x + t: how a source's field coordinates sit in its world. Scales live in
// the field's knot spacing, so curvatures computed in field coordinates are world curvatures.
#pragma once

#include "ridges/vec3.hpp"

namespace ridges {

struct RigidMotion {
  double R[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  Vec3 t{0, 0, 0};

  Vec3 apply(Vec3 p) const { return rotate(p) + t; }
  Vec3 rotate(Vec3 v) const {
    return {R[0][0] * v.x + R[0][1] * v.y + R[0][2] * v.z,
            R[1][0] * v.x + R[1][1] * v.y + R[1][2] * v.z,
            R[2][0] * v.x + R[2][1] * v.y + R[2][2] * v.z};
  }
  // R^T (p - t): from the world back to field coordinates.
  Vec3 apply_inverse(Vec3 p) const { return rotate_inverse(p - t); }
  Vec3 rotate_inverse(Vec3 v) const {
    return {R[0][0] * v.x + R[1][0] * v.y + R[2][0] * v.z,
            R[0][1] * v.x + R[1][1] * v.y + R[2][1] * v.z,
            R[0][2] * v.x + R[1][2] * v.y + R[2][2] * v.z};
  }
  bool is_identity() const {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (R[i][j] != (i == j ? 1.0 : 0.0)) return false;
    return t.x == 0 && t.y == 0 && t.z == 0;
  }
};

// Splits a 3x3 linear map A (columns = images of the axes) into a rotation and per-axis scales,
// A = R diag(scale). Throws ridges::Error when A has shear or a reflection it cannot represent.
void split_rotation_scale(const double A[3][3], double R[3][3], Vec3& scale);

}  // namespace ridges
