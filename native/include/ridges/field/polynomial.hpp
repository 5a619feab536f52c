// Polynomials in x, y, z with double coefficients, and a parser for their text form:
// numbers, x, y, z, + - * /, ^ with a non-negative integer exponent, and parentheses.
#pragma once

#include <array>
#include <map>
#include <string_view>

#include "ridges/vec3.hpp"

namespace ridges {

using Exponents = std::array<int, 3>;

class Polynomial {
 public:
  Polynomial() = default;
  static Polynomial constant(double value);
  static Polynomial variable(int axis);

  const std::map<Exponents, double>& terms() const { return terms_; }
  bool is_constant() const;
  double constant_term() const;
  // Highest exponent of each variable.
  Exponents degrees() const;
  int total_degree() const;

  // d^(a+b+c) p / dx^a dy^b dz^c at point p, by direct power-form evaluation.
  double derivative(Vec3 point, Exponents order) const;
  double operator()(Vec3 point) const { return derivative(point, {0, 0, 0}); }

  Polynomial operator+(const Polynomial& other) const;
  Polynomial operator-(const Polynomial& other) const;
  Polynomial operator*(const Polynomial& other) const;
  Polynomial scaled(double factor) const;
  Polynomial power(int exponent) const;
  // q(x) = p(x + offset): the same surface in a frame moved to `offset`.
  Polynomial translated(Vec3 offset) const;

 private:
  void add_term(Exponents e, double c);
  std::map<Exponents, double> terms_;
};

// Throws ridges::Error naming the column (1-based) where the text stops making sense.
Polynomial parse_polynomial(std::string_view text);

}  // namespace ridges
