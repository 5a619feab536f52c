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

  // The Hessian of f in full; third and fourth derivatives are read from the jet's slots.
  double H[3][3];
  for (int p = 0; p < 3; ++p)
    for (int q = 0; q < 3; ++q) H[p][q] = jet.d[kSlots.h[p][q]];
  const auto T3 = [&jet](int p, int q, int r) { return jet.d[kSlots.t3[p][q][r]]; };
  const auto T4 = [&jet](int p, int q, int r, int t) { return jet.d[kSlots.t4[p][q][r][t]]; };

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
  // t1 at the angle theta = atan2(2 h12, h11 - h22) / 2 from e1, by the half-angle formulas
  // (cos theta >= 0; theta = 0 where the form is round).
  double c = 1, sn = 0;
  if (radius > 0) {
    const double c2 = 0.5 * (h11 - h22) / radius, s2 = h12 / radius;
    if (c2 >= 0) {
      c = std::sqrt(0.5 * (1 + c2));
      sn = 0.5 * s2 / c;
    } else {
      sn = std::copysign(std::sqrt(0.5 * (1 - c2)), s2);
      c = 0.5 * s2 / sn;
    }
  }
  Vec3 t1 = c * e1 + sn * e2;
  int largest = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(t1[a]) > std::abs(t1[largest])) largest = a;
  if (t1[largest] < 0) t1 = -t1;
  out.t1 = t1;
  out.t2 = cross(n, t1);

  // Directional derivatives F_ij.. of f along the frame u = (t1, t2, n). The tensors are
  // symmetric, so only their distinct values are formed: a third-order value with m slots t2
  // (the rest t1) is G3t[m], with one slot n G3n[m]; a fourth-order one with m slots t2 G4t[m].
  // (Contracting every slot of the full tensors took a fifth of the time of a field evaluation.)
  const Vec3 u[3] = {out.t1, out.t2, n};
  double Fn[3];  // F(t_i, n), F(n, n)
  for (int i = 0; i < 3; ++i) Fn[i] = form2(u[i], n);
  // M[a][q][r] = T3(t_a, ., .): a symmetric matrix per tangent.
  double M[2][3][3];
  for (int a = 0; a < 2; ++a)
    for (int q = 0; q < 3; ++q)
      for (int r = q; r < 3; ++r)
        M[a][q][r] = M[a][r][q] =
            T3(0, q, r) * u[a][0] + T3(1, q, r) * u[a][1] + T3(2, q, r) * u[a][2];
  auto form = [](const double(&A)[3][3], Vec3 v, Vec3 w) {
    double s = 0;
    for (int q = 0; q < 3; ++q) s += (A[q][0] * w[0] + A[q][1] * w[1] + A[q][2] * w[2]) * v[q];
    return s;
  };
  const double G3t[4] = {form(M[0], u[0], u[0]), form(M[0], u[0], u[1]), form(M[0], u[1], u[1]),
                         form(M[1], u[1], u[1])};
  const double G3n[3] = {form(M[0], u[0], n), form(M[0], u[1], n), form(M[1], u[1], n)};
  // Q[a][r][t] = T4(t_a, t_a, ., .) and X[r][t] = T4(t1, t2, ., .).
  double Q[2][3][3], X[3][3];
  double pair[3][3][3];  // pair[0]: t1 t1^T, pair[1]: t2 t2^T, pair[2]: t1 t2^T
  for (int p = 0; p < 3; ++p)
    for (int q = 0; q < 3; ++q) {
      pair[0][p][q] = u[0][p] * u[0][q];
      pair[1][p][q] = u[1][p] * u[1][q];
      pair[2][p][q] = u[0][p] * u[1][q];
    }
  for (int r = 0; r < 3; ++r)
    for (int t = r; t < 3; ++t) {
      double s[3] = {0, 0, 0};
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q) {
          const double v = T4(p, q, r, t);
          s[0] += v * pair[0][p][q];
          s[1] += v * pair[1][p][q];
          s[2] += v * pair[2][p][q];
        }
      Q[0][r][t] = Q[0][t][r] = s[0];
      Q[1][r][t] = Q[1][t][r] = s[1];
      X[r][t] = X[t][r] = s[2];
    }
  const double G4t[5] = {form(Q[0], u[0], u[0]), form(Q[0], u[0], u[1]), form(Q[0], u[1], u[1]),
                         form(X, u[1], u[1]), form(Q[1], u[1], u[1])};

  // Height-function derivatives by the implicit function theorem (DESIGN.md section 3); the
  // principal frame makes h_12 = 0 and h_11, h_22 the curvatures. Indices are tangent slots
  // (0: t1, 1: t2); a value depends only on how many are 1.
  const double h2[2][2] = {{out.k1, 0.0}, {0.0, out.k2}};
  double h3[2][2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        h3[i][j][k] =
            -(G3t[i + j + k] + Fn[i] * h2[j][k] + Fn[j] * h2[i][k] + Fn[k] * h2[i][j]) / F3;
  double h4[5];  // h4[m]: m slots t2
  for (int m = 0; m < 5; ++m) {
    const int idx[4] = {0 + (m > 3), 0 + (m > 2), 0 + (m > 1), 0 + (m > 0)};
    const int i = idx[0], j = idx[1], k = idx[2], l = idx[3];
    const double six = G3n[i + j] * h2[k][l] + G3n[i + k] * h2[j][l] + G3n[i + l] * h2[j][k] +
                       G3n[j + k] * h2[i][l] + G3n[j + l] * h2[i][k] + G3n[k + l] * h2[i][j];
    const double four =
        Fn[i] * h3[j][k][l] + Fn[j] * h3[i][k][l] + Fn[k] * h3[i][j][l] + Fn[l] * h3[i][j][k];
    const double three = Fn[2] * (h2[i][j] * h2[k][l] + h2[i][k] * h2[j][l] + h2[i][l] * h2[j][k]);
    h4[m] = -(G4t[m] + six + four + three) / F3;
  }

  out.b = {h3[0][0][0], h3[0][0][1], h3[0][1][1], h3[1][1][1]};
  out.c = {h4[0], h4[1], h4[2], h4[3], h4[4]};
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
