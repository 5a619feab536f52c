// Value and every partial derivative up to order 4 of a trivariate field at one point.
#pragma once

#include <array>

#include "ridges/vec3.hpp"

namespace ridges {

// Partials are stored by total order (0, 1, 2, 3, 4), 35 numbers in all.
// jet_index(a, b, c) is the slot of d^(a+b+c) f / dx^a dy^b dz^c.
inline constexpr int kJetSize = 35;

constexpr int jet_index(int a, int b, int c) {
  // Number of multi-indices of total order < n is C(n+2, 3); within an order, sort by a desc,
  // then b desc: position = sum over larger a of (n - a' + 1) + (n - a - b).
  const int n = a + b + c;
  int index = n * (n + 1) * (n + 2) / 6;
  for (int a2 = n; a2 > a; --a2) index += n - a2 + 1;
  return index + (n - a - b);
}

struct FieldJet {
  std::array<double, kJetSize> d{};

  double value() const { return d[0]; }
  double operator()(int a, int b, int c) const { return d[jet_index(a, b, c)]; }
  double& operator()(int a, int b, int c) { return d[jet_index(a, b, c)]; }
  Vec3 gradient() const { return {d[1], d[2], d[3]}; }
  // Partial derivative along the listed axes (each 0, 1 or 2), e.g. partial({0, 0, 2}) = f_xxz.
  template <std::size_t N>
  double partial(const std::array<int, N>& axes) const {
    int e[3] = {0, 0, 0};
    for (int axis : axes) ++e[axis];
    return (*this)(e[0], e[1], e[2]);
  }
};

}  // namespace ridges
