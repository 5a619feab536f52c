#include "ridges/field/bspline_model_file.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>
#include <vector>

#include "ridges/error.hpp"

namespace ridges {

namespace {

struct Token {
  std::string text;
  int line;
};

class TokenReader {
 public:
  TokenReader(std::istream& in, std::string name) : name_(std::move(name)) {
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
      std::istringstream words(line);
      for (std::string w; words >> w;) tokens_.push_back({w, number});
    }
    if (in.bad()) throw Error(name_ + ": read error");
  }

  [[noreturn]] void fail(const std::string& what) const {
    const int line =
        pos_ < tokens_.size() ? tokens_[pos_].line : (tokens_.empty() ? 1 : tokens_.back().line);
    throw Error(name_ + ":" + std::to_string(line) + ": " + what);
  }
  bool done() const { return pos_ >= tokens_.size(); }
  const std::string& peek() const {
    if (done()) fail("unexpected end of file");
    return tokens_[pos_].text;
  }
  std::string word() {
    const std::string& w = peek();
    ++pos_;
    return w;
  }
  void expect(const std::string& keyword) {
    if (done() || peek() != keyword)
      fail("expected '" + keyword + "'" + (done() ? "" : ", found '" + peek() + "'"));
    ++pos_;
  }
  double number() {
    const std::string& w = peek();
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(w, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != w.size() || !std::isfinite(v)) fail("expected a finite number, found '" + w + "'");
    ++pos_;
    return v;
  }
  int integer(int lo, int hi, const std::string& what) {
    const std::string& w = peek();
    std::size_t used = 0;
    long v = 0;
    try {
      v = std::stol(w, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != w.size()) fail("expected an integer " + what + ", found '" + w + "'");
    if (v < lo || v > hi)
      fail(what + " " + w + " is out of range " + std::to_string(lo) + ".." + std::to_string(hi));
    ++pos_;
    return static_cast<int>(v);
  }

 private:
  std::string name_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
};

}  // namespace

BSplineModel parse_bspline_model(std::istream& in, const std::string& name) {
  TokenReader r(in, name);
  if (r.done() || r.peek() != "ridges-bspline")
    r.fail("not a Ridges B-spline model (it must start with 'ridges-bspline 1')");
  r.word();
  if (r.integer(0, 1000, "format version") != 1) r.fail("unsupported format version");
  r.expect("degree");
  Index3 degree;
  for (int a = 0; a < 3; ++a) degree[a] = r.integer(kMinFieldDegree, kMaxDegree, "degree");
  std::optional<Interior> interior;
  if (!r.done() && r.peek() == "interior") {
    r.word();
    const std::string side = r.word();
    if (side == "below")
      interior = Interior::Below;
    else if (side == "above")
      interior = Interior::Above;
    else
      r.fail("interior must be 'below' or 'above', found '" + side + "'");
  }
  std::vector<std::vector<double>> knots(3);
  static const char* const axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    r.expect("knots");
    r.expect(axes[a]);
    while (!r.done() && r.peek() != "knots" && r.peek() != "coefficients")
      knots[a].push_back(r.number());
  }
  r.expect("coefficients");
  Index3 n;
  for (int a = 0; a < 3; ++a) n[a] = r.integer(1, 1 << 16, "coefficient count");
  const std::size_t total = static_cast<std::size_t>(n[0]) * n[1] * n[2];
  if (total > (std::size_t{1} << 31)) r.fail("coefficient grid is too large");
  std::vector<double> values;
  values.reserve(total);
  while (!r.done() && values.size() < total) values.push_back(r.number());
  if (values.size() < total)
    r.fail("expected " + std::to_string(total) + " coefficients, found " +
           std::to_string(values.size()));
  if (!r.done()) r.fail("unexpected text after the coefficients");
  try {
    std::array<KnotVector, 3> kv = {KnotVector(degree[0], std::move(knots[0])),
                                    KnotVector(degree[1], std::move(knots[1])),
                                    KnotVector(degree[2], std::move(knots[2]))};
    return {BSplineField(std::move(kv), std::make_shared<DenseCoefficients>(n, std::move(values))),
            interior};
  } catch (const Error& e) {
    throw Error(name + ": " + e.what());
  }
}

BSplineModel read_bspline_model(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open file");
  return parse_bspline_model(in, path);
}

void write_bspline_model(std::ostream& out, const BSplineField& field,
                         std::optional<Interior> interior) {
  static const char* const axes[] = {"x", "y", "z"};
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  out << "ridges-bspline 1\n";
  out << "degree " << field.knots(0).degree() << ' ' << field.knots(1).degree() << ' '
      << field.knots(2).degree() << '\n';
  if (interior) out << "interior " << (*interior == Interior::Above ? "above" : "below") << '\n';
  for (int a = 0; a < 3; ++a) {
    out << "knots " << axes[a];
    for (double t : field.knots(a).knots()) out << ' ' << t;
    out << '\n';
  }
  const Index3 n = field.coefficients().size();
  out << "coefficients " << n[0] << ' ' << n[1] << ' ' << n[2] << '\n';
  std::vector<double> row(n[0]);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j) {
      field.coefficients().gather({0, j, k}, {n[0], 1, 1}, row.data());
      for (int i = 0; i < n[0]; ++i) out << (i ? " " : "") << row[i];
      out << '\n';
    }
}

}  // namespace ridges
