#include "ridges/surface/monge_jet.hpp"

#include <cmath>

#include "ridges/error.hpp"

namespace ridges {

namespace {

// Any unit tangent vector orthogonal to n (Duff et al., "Building an orthonormal basis,
// revisited", 2017): continuous everywhere but one half-line, branch-free.
void tangent_basis(Vec3 n, Vec3& e1, Vec3& e2) {
  const double sign = std::copysign(1.0, n.z);
  const double a = -1.0 / (sign + n.z);
  const double b = n.x * n.y * a;
  e1 = {1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x};
  e2 = {b, sign + n.y * n.y * a, -n.y};
}

// Jet slots of the full symmetric derivative tensors, so they are filled by table lookup.
struct TensorSlots {
  int h[3][3];
  int t3[3][3][3];
  int t4[3][3][3][3];
};

constexpr TensorSlots make_slots() {
  TensorSlots s{};
  for (int p = 0; p < 3; ++p)
    for (int q = 0; q < 3; ++q) {
      int e2[3] = {0, 0, 0};
      ++e2[p];
      ++e2[q];
      s.h[p][q] = jet_index(e2[0], e2[1], e2[2]);
      for (int r = 0; r < 3; ++r) {
        int e3[3] = {e2[0], e2[1], e2[2]};
        ++e3[r];
        s.t3[p][q][r] = jet_index(e3[0], e3[1], e3[2]);
        for (int t = 0; t < 3; ++t) {
          int e4[3] = {e3[0], e3[1], e3[2]};
          ++e4[t];
          s.t4[p][q][r][t] = jet_index(e4[0], e4[1], e4[2]);
        }
      }
    }
  return s;
}

constexpr TensorSlots kSlots = make_slots();

}  // namespace

bool compute_monge_jet(const FieldJet& jet, Interior interior, MongeJet& out) {
  const Vec3 g = jet.gradient();
  const double gn = norm(g);
  if (!(gn > 0) || !std::isfinite(gn)) return false;
  out.gradient_norm = gn;
  const Vec3 n = (interior_sign(interior) / gn) * g;
  out.normal = n;

  // Full symmetric derivative tensors of f.
  double H[3][3], T3[3][3][3], T4[3][3][3][3];
  for (int p = 0; p < 3; ++p)
    for (int q = 0; q < 3; ++q) {
      H[p][q] = jet.d[kSlots.h[p][q]];
      for (int r = 0; r < 3; ++r) {
        T3[p][q][r] = jet.d[kSlots.t3[p][q][r]];
        for (int t = 0; t < 3; ++t) T4[p][q][r][t] = jet.d[kSlots.t4[p][q][r][t]];
      }
    }

  // Second fundamental form in an arbitrary tangent frame, then the principal frame.
  // Height function z = h(x, y) along n: h_ab = -F_ab / F_3 with F_3 = <grad f, n>.
  const double F3 = dot(g, n);
  Vec3 e1, e2;
  tangent_basis(n, e1, e2);
  auto form2 = [&H](Vec3 u, Vec3 v) {
    double s = 0;
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) s += H[p][q] * u[p] * v[q];
    return s;
  };
  const double h11 = -form2(e1, e1) / F3, h12 = -form2(e1, e2) / F3, h22 = -form2(e2, e2) / F3;
  const double mean = 0.5 * (h11 + h22);
  const double radius = std::hypot(0.5 * (h11 - h22), h12);
  out.k1 = mean + radius;
  out.k2 = mean - radius;
  const double theta = 0.5 * std::atan2(2.0 * h12, h11 - h22);
  Vec3 t1 = std::cos(theta) * e1 + std::sin(theta) * e2;
  int largest = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(t1[a]) > std::abs(t1[largest])) largest = a;
  if (t1[largest] < 0) t1 = -t1;
  out.t1 = t1;
  out.t2 = cross(n, t1);

  // Directional derivatives F_ij.. of f along the frame u = (t1, t2, n).
  const Vec3 u[3] = {out.t1, out.t2, n};
  double F[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) F[i][j] = form2(u[i], u[j]);
  // Contract one slot at a time: each stage costs 81 multiply-adds or fewer.
  double T3u[3][3][3];  // T3u[k][p][q] = sum_r T3[p][q][r] u_k[r]
  for (int k = 0; k < 3; ++k)
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q)
        T3u[k][p][q] = T3[p][q][0] * u[k][0] + T3[p][q][1] * u[k][1] + T3[p][q][2] * u[k][2];
  double T3uu[3][3][3];  // T3uu[j][k][p] = sum_q T3u[k][p][q] u_j[q]
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k)
      for (int p = 0; p < 3; ++p)
        T3uu[j][k][p] = T3u[k][p][0] * u[j][0] + T3u[k][p][1] * u[j][1] + T3u[k][p][2] * u[j][2];
  double G3[3][3][3];  // G3[i][j][k] = F_ijk
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        G3[i][j][k] = T3uu[j][k][0] * u[i][0] + T3uu[j][k][1] * u[i][1] + T3uu[j][k][2] * u[i][2];
  // Fourth order: only tangent slots (t1, t2) are needed.
  double T4u[2][3][3][3];  // T4u[l][p][q][r] = sum_t T4[p][q][r][t] u_l[t]
  for (int l = 0; l < 2; ++l)
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q)
        for (int r = 0; r < 3; ++r)
          T4u[l][p][q][r] =
              T4[p][q][r][0] * u[l][0] + T4[p][q][r][1] * u[l][1] + T4[p][q][r][2] * u[l][2];
  double T4uu[2][2][3][3];  // T4uu[k][l][p][q] = sum_r T4u[l][p][q][r] u_k[r]
  for (int k = 0; k < 2; ++k)
    for (int l = 0; l < 2; ++l)
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q)
          T4uu[k][l][p][q] =
              T4u[l][p][q][0] * u[k][0] + T4u[l][p][q][1] * u[k][1] + T4u[l][p][q][2] * u[k][2];
  double T4uuu[2][2][2][3];  // T4uuu[j][k][l][p] = sum_q T4uu[k][l][p][q] u_j[q]
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < 2; ++k)
      for (int l = 0; l < 2; ++l)
        for (int p = 0; p < 3; ++p)
          T4uuu[j][k][l][p] =
              T4uu[k][l][p][0] * u[j][0] + T4uu[k][l][p][1] * u[j][1] + T4uu[k][l][p][2] * u[j][2];
  double G4[2][2][2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        for (int l = 0; l < 2; ++l)
          G4[i][j][k][l] = T4uuu[j][k][l][0] * u[i][0] + T4uuu[j][k][l][1] * u[i][1] +
                           T4uuu[j][k][l][2] * u[i][2];

  // Height-function derivatives by the implicit function theorem (DESIGN.md section 3); the
  // principal frame makes h_12 = 0 and h_11, h_22 the curvatures.
  const double h2[2][2] = {{out.k1, 0.0}, {0.0, out.k2}};
  double h3[2][2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        h3[i][j][k] =
            -(G3[i][j][k] + F[i][2] * h2[j][k] + F[j][2] * h2[i][k] + F[k][2] * h2[i][j]) / F3;
  double h4[2][2][2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        for (int l = 0; l < 2; ++l) {
          const double six = G3[i][j][2] * h2[k][l] + G3[i][k][2] * h2[j][l] +
                             G3[i][l][2] * h2[j][k] + G3[j][k][2] * h2[i][l] +
                             G3[j][l][2] * h2[i][k] + G3[k][l][2] * h2[i][j];
          const double four = F[i][2] * h3[j][k][l] + F[j][2] * h3[i][k][l] +
                              F[k][2] * h3[i][j][l] + F[l][2] * h3[i][j][k];
          const double three =
              F[2][2] * (h2[i][j] * h2[k][l] + h2[i][k] * h2[j][l] + h2[i][l] * h2[j][k]);
          h4[i][j][k][l] = -(G4[i][j][k][l] + six + four + three) / F3;
        }

  out.b = {h3[0][0][0], h3[0][0][1], h3[0][1][1], h3[1][1][1]};
  out.c = {h4[0][0][0][0], h4[0][0][0][1], h4[0][0][1][1], h4[0][1][1][1], h4[1][1][1][1]};
  out.phi1 = out.b[0];
  out.phi2 = out.b[3];
  const double k1 = out.k1, k2 = out.k2;
  out.P1 = 3 * out.b[1] * out.b[1] + (k1 - k2) * (out.c[0] - 3 * k1 * k1 * k1);
  out.P2 = 3 * out.b[2] * out.b[2] + (k2 - k1) * (out.c[4] - 3 * k2 * k2 * k2);
  return true;
}

MongeJet monge_jet_at(const Surface& surface, Vec3 p) {
  MongeJet out;
  if (!compute_monge_jet(surface.field->evaluate(p, 4), surface.interior, out))
    throw Error("the field's gradient vanishes at the surface point; no tangent plane");
  return out;
}

}  // namespace ridges
