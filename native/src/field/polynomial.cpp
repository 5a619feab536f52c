#include "ridges/field/polynomial.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string>

#include "ridges/error.hpp"
#include "ridges/field/knot_vector.hpp"

namespace ridges {

Polynomial Polynomial::constant(double value) {
  Polynomial p;
  p.add_term({0, 0, 0}, value);
  return p;
}

Polynomial Polynomial::variable(int axis) {
  Polynomial p;
  Exponents e{0, 0, 0};
  e[axis] = 1;
  p.add_term(e, 1.0);
  return p;
}

void Polynomial::add_term(Exponents e, double c) {
  if (c == 0.0) return;
  auto [it, inserted] = terms_.emplace(e, c);
  if (!inserted) {
    it->second += c;
    if (it->second == 0.0) terms_.erase(it);
  }
}

bool Polynomial::is_constant() const {
  return terms_.empty() || (terms_.size() == 1 && terms_.begin()->first == Exponents{0, 0, 0});
}

double Polynomial::constant_term() const {
  auto it = terms_.find({0, 0, 0});
  return it == terms_.end() ? 0.0 : it->second;
}

Exponents Polynomial::degrees() const {
  Exponents d{0, 0, 0};
  for (const auto& [e, c] : terms_)
    for (int a = 0; a < 3; ++a) d[a] = std::max(d[a], e[a]);
  return d;
}

int Polynomial::total_degree() const {
  int d = 0;
  for (const auto& [e, c] : terms_) d = std::max(d, e[0] + e[1] + e[2]);
  return d;
}

double Polynomial::derivative(Vec3 point, Exponents order) const {
  double sum = 0;
  for (const auto& [e, c] : terms_) {
    double term = c;
    for (int a = 0; a < 3 && term != 0.0; ++a) {
      if (order[a] > e[a]) {
        term = 0;
        break;
      }
      for (int k = 0; k < order[a]; ++k) term *= e[a] - k;
      term *= std::pow(point[a], e[a] - order[a]);
    }
    sum += term;
  }
  return sum;
}

Polynomial Polynomial::operator+(const Polynomial& other) const {
  Polynomial r = *this;
  for (const auto& [e, c] : other.terms_) r.add_term(e, c);
  return r;
}

Polynomial Polynomial::operator-(const Polynomial& other) const {
  return *this + other.scaled(-1);
}

Polynomial Polynomial::operator*(const Polynomial& other) const {
  Polynomial r;
  for (const auto& [e1, c1] : terms_)
    for (const auto& [e2, c2] : other.terms_)
      r.add_term({e1[0] + e2[0], e1[1] + e2[1], e1[2] + e2[2]}, c1 * c2);
  return r;
}

Polynomial Polynomial::scaled(double factor) const {
  Polynomial r;
  for (const auto& [e, c] : terms_) r.add_term(e, c * factor);
  return r;
}

Polynomial Polynomial::power(int exponent) const {
  Polynomial result = constant(1.0), base = *this;
  for (; exponent > 0; exponent >>= 1) {
    if (exponent & 1) result = result * base;
    if (exponent > 1) base = base * base;
  }
  return result;
}

Polynomial Polynomial::translated(Vec3 offset) const {
  Polynomial out;
  for (const auto& [e, c] : terms_) {
    Polynomial term = constant(c);
    for (int a = 0; a < 3; ++a)
      if (e[a] > 0) term = term * (variable(a) + constant(offset[a])).power(e[a]);
    out = out + term;
  }
  return out;
}

namespace {

// Recursive-descent parser, bounded for hostile text: nesting deeper than kMaxNesting is refused
// (the recursion would overflow the stack), and so is any product or power whose degree in a
// variable would pass kMaxDegree, the most a field takes, before it is expanded. Grammar:
//   expr  := term (('+' | '-') term)*
//   term  := unary (('*' | '/') unary)*
//   unary := ('+' | '-') unary | power
//   power := primary ('^' integer)?
//   primary := number | 'x' | 'y' | 'z' | '(' expr ')'
class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) {}

  Polynomial parse() {
    skip_space();
    if (pos_ == text_.size()) fail("the polynomial is empty");
    Polynomial p = expr();
    skip_space();
    if (pos_ != text_.size()) fail(std::string("unexpected '") + text_[pos_] + "'");
    return p;
  }

 private:
  static constexpr int kMaxExponent = 64;
  static constexpr int kMaxNesting = 256;

  // Counts the nesting of parentheses and unary signs while a rule recurses.
  class Nested {
   public:
    explicit Nested(Parser& p) : p_(p) {
      if (++p_.depth_ > kMaxNesting)
        p_.fail("nested more than " + std::to_string(kMaxNesting) + " levels deep");
    }
    ~Nested() { --p_.depth_; }
    Nested(const Nested&) = delete;
    Nested& operator=(const Nested&) = delete;

   private:
    Parser& p_;
  };

  // Refuses, at `at`, a result whose degree in some variable would be `degrees`, above the limit.
  void check_degrees(const Exponents& degrees, std::size_t at) {
    static const char* const axes[] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a)
      if (degrees[a] > kMaxDegree) {
        pos_ = at;
        fail("degree " + std::to_string(degrees[a]) + " in " + axes[a] +
             "; the highest supported B-spline degree is " + std::to_string(kMaxDegree));
      }
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw Error("polynomial: at column " + std::to_string(pos_ + 1) + ": " + what + "\n  " +
                std::string(text_) + "\n  " + std::string(pos_, ' ') + "^");
  }
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool accept(char ch) {
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == ch) {
      ++pos_;
      return true;
    }
    return false;
  }

  Polynomial expr() {
    Polynomial p = term();
    for (;;) {
      if (accept('+'))
        p = p + term();
      else if (accept('-'))
        p = p - term();
      else
        return p;
    }
  }

  Polynomial term() {
    Polynomial p = unary();
    for (;;) {
      if (accept('*')) {
        const std::size_t at = pos_ - 1;
        const Polynomial q = unary();
        const Exponents a = p.degrees(), b = q.degrees();
        check_degrees({a[0] + b[0], a[1] + b[1], a[2] + b[2]}, at);
        p = p * q;
      } else if (accept('/')) {
        const std::size_t at = pos_;
        Polynomial d = unary();
        if (!d.is_constant()) {
          pos_ = at;
          fail("can only divide by a constant");
        }
        if (d.constant_term() == 0.0) {
          pos_ = at;
          fail("division by zero");
        }
        p = p.scaled(1.0 / d.constant_term());
      } else {
        return p;
      }
    }
  }

  Polynomial unary() {
    const Nested nested(*this);
    if (accept('-')) return unary().scaled(-1.0);
    if (accept('+')) return unary();
    return power();
  }

  Polynomial power() {
    Polynomial base = primary();
    if (!accept('^')) return base;
    skip_space();
    const std::size_t start = pos_;
    while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    if (start == pos_) fail("expected a non-negative integer exponent after '^'");
    const int exponent = std::atoi(std::string(text_.substr(start, pos_ - start)).c_str());
    if (pos_ - start > 3 || exponent > kMaxExponent) {
      pos_ = start;
      fail("exponent is too large");
    }
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == '^') fail("write (a^b)^c: '^' does not chain");
    const Exponents d = base.degrees();
    check_degrees({d[0] * exponent, d[1] * exponent, d[2] * exponent}, start);
    return base.power(exponent);
  }

  Polynomial primary() {
    skip_space();
    if (pos_ == text_.size()) fail("expected a number, x, y, z or '(' but the text ends");
    const char ch = text_[pos_];
    if (ch == '(') {
      const Nested nested(*this);
      ++pos_;
      Polynomial p = expr();
      if (!accept(')')) fail("expected ')'");
      return p;
    }
    if (ch == 'x' || ch == 'y' || ch == 'z' || ch == 'X' || ch == 'Y' || ch == 'Z') {
      ++pos_;
      return Polynomial::variable(std::tolower(ch) - 'x');
    }
    if (std::isdigit(static_cast<unsigned char>(ch)) || ch == '.') return number();
    fail(std::string("unexpected '") + ch + "'");
  }

  Polynomial number() {
    const std::string rest(text_.substr(pos_));
    char* end = nullptr;
    const double value = std::strtod(rest.c_str(), &end);
    if (end == rest.c_str()) fail("malformed number");
    const std::size_t used = static_cast<std::size_t>(end - rest.c_str());
    // strtod would also read "inf", "nan" and hex floats; only decimal numbers are allowed.
    for (std::size_t i = 0; i < used; ++i) {
      const char c = rest[i];
      if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' ||
            c == '+' || c == '-'))
        fail("malformed number");
    }
    if (!std::isfinite(value)) fail("number out of range");
    pos_ += used;
    return Polynomial::constant(value);
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace

Polynomial parse_polynomial(std::string_view text) {
  return Parser(text).parse();
}

}  // namespace ridges
