#include "ridges/run/placement.hpp"

#include <cmath>

#include "ridges/error.hpp"

namespace ridges {

Placement Placement::from_rows(const double rows[16]) {
  Placement p;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) p.m[r][c] = rows[4 * r + c];
  return p;
}

Vec3 Placement::apply(Vec3 p) const {
  Vec3 out;
  for (int r = 0; r < 3; ++r) out[r] = m[r][0] * p.x + m[r][1] * p.y + m[r][2] * p.z + m[r][3];
  return out;
}

std::optional<double> Placement::uniform_scale() const {
  // A^T A = s^2 I for a similarity.
  double g[3][3];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) g[a][b] = m[0][a] * m[0][b] + m[1][a] * m[1][b] + m[2][a] * m[2][b];
  const double s2 = (g[0][0] + g[1][1] + g[2][2]) / 3;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (std::abs(g[a][b] - (a == b ? s2 : 0.0)) > 1e-6 * s2) return std::nullopt;
  return std::sqrt(s2);
}

void validate_placement(const Placement& p) {
  for (const auto& row : p.m)
    for (double v : row)
      if (!std::isfinite(v)) throw Error("the world matrix is not finite");
  const auto& m = p.m;
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  if (!(std::abs(det) > 0)) throw Error("the world matrix is singular (a zero scale?)");
}

TriangleMesh placed_mesh(const TriangleMesh& mesh, const Placement& p) {
  TriangleMesh out;
  out.faces = mesh.faces;
  out.xyz.resize(mesh.xyz.size());
  for (std::size_t v = 0; v + 2 < mesh.xyz.size(); v += 3) {
    const Vec3 q = p.apply({mesh.xyz[v], mesh.xyz[v + 1], mesh.xyz[v + 2]});
    for (int r = 0; r < 3; ++r) out.xyz[v + r] = static_cast<float>(q[r]);
  }
  return out;
}

std::optional<std::string> to_world(ExtractionResult& result, SurfaceMesh* surface,
                                    const RigidMotion& w, const std::optional<Placement>& after) {
  auto move = [&](Vec3 p) {
    const Vec3 q = w.apply(p);
    return after ? after->apply(q) : q;
  };
  if (!w.is_identity() || after) {
    for (Ridge& r : result.ridges)
      for (Vec3& p : r.points) p = move(p);
    for (Umbilic& u : result.umbilics) u.position = move(u.position);
    if (surface)
      for (Vec3& v : surface->vertices) v = move(v);
  }
  if (!after) return std::nullopt;
  const std::optional<double> s = after->uniform_scale();
  if (!s)
    return "the placement's scale is not uniform: ridges are moved by it, but their "
           "curvatures are those of the unscaled source";
  if (*s != 1.0) {
    // Curvatures scale as 1/s, P as 1/s^4; strength and sharpness are scale-free.
    for (Ridge& r : result.ridges) {
      for (double& k : r.k1) k /= *s;
      for (double& k : r.k2) k /= *s;
      for (double& P : r.P) P /= std::pow(*s, 4);
      r.length *= *s;
    }
    for (Umbilic& u : result.umbilics) u.k /= *s;
  }
  return std::nullopt;
}

Vec3 to_field(const RigidMotion& w, Vec3 p) {
  return w.apply_inverse(p);
}

}  // namespace ridges
