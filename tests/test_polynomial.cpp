// The polynomial parser and the exact polynomial-to-Bezier source.
#include <gtest/gtest.h>

#include <chrono>

#include <cstdio>
#include <random>

#include "ridges/error.hpp"
#include "ridges/field/polynomial.hpp"
#include "ridges/field/polynomial_field.hpp"

namespace ridges {
namespace {

// Size of the order-n derivative tensor of p at x, summing the terms' magnitudes: the scale that
// "relative error" of one of its components is measured against (a component can vanish).
double derivative_scale(const Polynomial& p, Vec3 x, int n) {
  double scale = 1.0;
  for (int a = 0; a <= n; ++a)
    for (int b = 0; a + b <= n; ++b) {
      double sum = 0;
      for (const auto& [e, v] : p.terms()) {
        const Polynomial single =
            (Polynomial::variable(0).power(e[0]) * Polynomial::variable(1).power(e[1]) *
             Polynomial::variable(2).power(e[2]))
                .scaled(v);
        sum += std::abs(single.derivative(x, {a, b, n - a - b}));
      }
      scale = std::max(scale, sum);
    }
  return scale;
}

// Every partial to order 4 of the field at x against the power form, to 1e-12 relative.
void expect_reproduces(const BSplineField& f, const Polynomial& p, Vec3 x,
                       const std::string& what) {
  const FieldJet jet = f.evaluate(x);
  for (int n = 0; n <= 4; ++n) {
    const double scale = derivative_scale(p, x, n);
    for (int a = 0; a <= n; ++a)
      for (int b = 0; a + b <= n; ++b) {
        const double exact = p.derivative(x, {a, b, n - a - b});
        EXPECT_NEAR(jet(a, b, n - a - b), exact, 1e-12 * scale)
            << what << " partial " << a << b << n - a - b;
      }
  }
}

std::string error_of(const std::string& text) {
  try {
    parse_polynomial(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(PolynomialParser, FollowsPrecedenceAndUnaryMinus) {
  const Vec3 p{1.5, -2.0, 0.25};
  EXPECT_DOUBLE_EQ(parse_polynomial("-x^2")(p), -2.25);
  EXPECT_DOUBLE_EQ(parse_polynomial("2*x+3*y*z")(p), 3.0 - 1.5);
  EXPECT_DOUBLE_EQ(parse_polynomial("(x+y)^3/4")(p), -0.125 / 4);
  EXPECT_DOUBLE_EQ(parse_polynomial("x - -y")(p), -0.5);
  EXPECT_DOUBLE_EQ(parse_polynomial(" 1.5e1 * Z ")(p), 3.75);
  EXPECT_DOUBLE_EQ(parse_polynomial("x/2/2")(p), 0.375);
  const Polynomial tangle = parse_polynomial("x^4-5*x^2+y^4-5*y^2+z^4-5*z^2+11.8");
  EXPECT_EQ(tangle.terms().size(), 7u);
  EXPECT_EQ(tangle.degrees(), (Exponents{4, 4, 4}));
}

TEST(PolynomialParser, SaysWhereTheTextIsWrong) {
  EXPECT_NE(error_of("x^2+*y").find("column 5"), std::string::npos);
  EXPECT_NE(error_of("x^2+(y").find("expected ')'"), std::string::npos);
  EXPECT_NE(error_of("x/y").find("divide by a constant"), std::string::npos);
  EXPECT_NE(error_of("x/(1-1)").find("division by zero"), std::string::npos);
  EXPECT_NE(error_of("x^y").find("exponent"), std::string::npos);
  EXPECT_NE(error_of("x^-2").find("exponent"), std::string::npos);
  EXPECT_NE(error_of("2^2^2").find("does not chain"), std::string::npos);
  EXPECT_NE(error_of("sin(x)").find("unexpected 's'"), std::string::npos);
  EXPECT_NE(error_of("").find("empty"), std::string::npos);
  EXPECT_NE(error_of("x y").find("column 3"), std::string::npos);
  EXPECT_NE(error_of("nan").find("unexpected"), std::string::npos);
  EXPECT_NE(error_of("x^999999").find("too large"), std::string::npos);
}

// Hostile text is refused quickly and without recursing off the stack (before: a stack overflow
// for deep nesting, and the degree was only checked after an expansion that never finished).
TEST(PolynomialParser, RefusesHostileTextQuickly) {
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_NE(error_of(std::string(30000, '(') + "x" + std::string(30000, ')')).find("nested"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(60000, '-') + "x").find("nested"), std::string::npos);
  EXPECT_NE(error_of("(x+y+z+1)^64").find("degree 64 in x"), std::string::npos);
  EXPECT_NE(error_of("((x+y+z+1)^64)^64").find("degree"), std::string::npos);
  std::string product = "(x+y+1)";
  for (int i = 0; i < 2000; ++i) product += "*(x+y+z+1)";
  EXPECT_NE(error_of(product).find("degree 8 in x"), std::string::npos);
  EXPECT_NE(error_of("x^4*y^2*x^4").find("column 8"), std::string::npos);  // where it passes 7
  // Within the limits: deep but legal nesting, and degree 7 exactly.
  EXPECT_EQ(parse_polynomial(std::string(100, '(') + "x" + std::string(100, ')')).total_degree(),
            1);
  EXPECT_EQ(parse_polynomial("(x+1)^7*y^7").degrees(), (Exponents{7, 7, 0}));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(seconds, 2.0);
}

TEST(PolynomialField, ReproducesValueAndDerivativesTo1e12) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coef(-3.0, 3.0);
  const Box box{{-2.0, -1.0, 0.5}, {3.0, 2.5, 4.0}};
  for (int trial = 0; trial < 5; ++trial) {
    // A random polynomial of degree up to 6 per variable, written out as text.
    std::string text;
    Polynomial reference;
    std::uniform_int_distribution<int> deg(0, 6);
    for (int t = 0; t < 12; ++t) {
      const Exponents e{deg(rng), deg(rng), deg(rng)};
      const double c = coef(rng);
      char buf[128];
      std::snprintf(buf, sizeof buf, "%+.17g*x^%d*y^%d*z^%d", c, e[0], e[1], e[2]);
      text += buf;
      reference =
          reference + (Polynomial::variable(0).power(e[0]) * Polynomial::variable(1).power(e[1]) *
                       Polynomial::variable(2).power(e[2]))
                          .scaled(c);
    }
    const BSplineField f = make_polynomial_field(parse_polynomial(text), box);
    EXPECT_EQ(f.domain().lo.x, box.lo.x);
    EXPECT_EQ(f.domain().hi.z, box.hi.z);
    std::uniform_real_distribution<double> ux(box.lo.x, box.hi.x), uy(box.lo.y, box.hi.y),
        uz(box.lo.z, box.hi.z);
    for (int s = 0; s < 40; ++s) expect_reproduces(f, reference, {ux(rng), uy(rng), uz(rng)}, text);
  }
}

TEST(PolynomialField, ReproducesThePaperSurfacesTo1e12) {
  struct Case {
    const char* text;
    double half;
  } cases[] = {{"x^4-5*x^2+y^4-5*y^2+z^4-5*z^2+11.8", 3.0},
               {"x^6+y^6+z^6+20*(x^4*y^2+y^4*z^2+z^4*x^2)-1", 1.2},
               {"x^2/9+y^2/4+z^2-1", 3.5}};
  std::mt19937_64 rng(8);
  for (const Case& c : cases) {
    const Polynomial p = parse_polynomial(c.text);
    const BSplineField f =
        make_polynomial_field(p, Box{{-c.half, -c.half, -c.half}, {c.half, c.half, c.half}});
    std::uniform_real_distribution<double> u(-c.half, c.half);
    for (int s = 0; s < 200; ++s) expect_reproduces(f, p, {u(rng), u(rng), u(rng)}, c.text);
  }
}

TEST(PolynomialField, RejectsBadBoxesAndHighDegrees) {
  const Polynomial p = parse_polynomial("x^2+y^2+z^2-1");
  EXPECT_THROW(make_polynomial_field(p, Box{{-1, -1, -1}, {1, -1, 1}}), Error);
  EXPECT_THROW(make_polynomial_field(p, Box{{-1, -1, 2}, {1, 1, 1}}), Error);
  EXPECT_THROW(make_polynomial_field(parse_polynomial("x^8"), Box{{-1, -1, -1}, {1, 1, 1}}), Error);
  const BSplineField f = make_polynomial_field(p, Box{{-1, -1, -1}, {1, 1, 1}});
  EXPECT_EQ(f.degree(), (Index3{3, 3, 3}));
}

}  // namespace
}  // namespace ridges
