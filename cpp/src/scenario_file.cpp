#include "graspopt/scenario_file.hpp"

#include "graspopt/generators.hpp"
#include "graspopt/geometry.hpp"
#include "graspopt/hand_model.hpp"
#include "graspopt/solid.hpp"
#include "graspopt/spatial_generators.hpp"
#include "graspopt/urdf_hand.hpp"
#include "input_file.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <clocale>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <locale.h>
#include <set>
#include <sstream>

namespace graspopt {

// ------------------------------------------------------------------------------------------- expressions
namespace {

/// Recursive descent over Python's grammar for + - * / (unary signs bind
/// tighter than * and /), floats throughout, as the Python reader's ast walk did.
class Expression {
 public:
  explicit Expression(std::string_view text) : s_(text) {}

  std::optional<double> parse() {
    for (char c : s_)
      if (!std::strchr("0123456789eE+-*/(). pi", c) || c == '\0') return std::nullopt;
    while (!s_.empty() && s_.front() == ' ') s_.remove_prefix(1);
    while (!s_.empty() && s_.back() == ' ') s_.remove_suffix(1);
    double v = 0.0;
    if (!sum(v)) return std::nullopt;
    skip();
    if (i_ != s_.size()) return std::nullopt;
    return v;
  }

 private:
  void skip() {
    while (i_ < s_.size() && s_[i_] == ' ') ++i_;
  }
  bool peek(char c) {
    skip();
    return i_ < s_.size() && s_[i_] == c;
  }
  bool sum(double& v) {
    if (!product(v)) return false;
    while (peek('+') || peek('-')) {
      const char op = s_[i_++];
      double r = 0.0;
      if (!product(r)) return false;
      v = op == '+' ? v + r : v - r;
    }
    return true;
  }
  bool product(double& v) {
    if (!unary(v)) return false;
    while (peek('*') || peek('/')) {
      const char op = s_[i_++];
      if (i_ < s_.size() && s_[i_] == op) return false;  // ** and // are not in the language
      double r = 0.0;
      if (!unary(r)) return false;
      if (op == '/' && r == 0.0) return false;  // Python: ZeroDivisionError
      v = op == '*' ? v * r : v / r;
    }
    return true;
  }
  bool unary(double& v) {
    if (++depth_ > kMaxExpressionDepth) return false;  // a deeply nested string is an error, not a stack overflow
    bool ok = false;
    if (peek('-') || peek('+')) {
      const char op = s_[i_++];
      ok = unary(v);
      if (op == '-') v = -v;
    } else {
      ok = atom(v);
    }
    --depth_;
    return ok;
  }
  bool atom(double& v) {
    skip();
    if (i_ >= s_.size()) return false;
    const char c = s_[i_];
    if (c == '(') {
      ++i_;
      if (!sum(v) || !peek(')')) return false;
      ++i_;
      return true;
    }
    if (std::isalpha(static_cast<unsigned char>(c))) {  // a name: only pi
      size_t j = i_;
      while (j < s_.size() && std::isalnum(static_cast<unsigned char>(s_[j]))) ++j;
      if (s_.substr(i_, j - i_) != "pi") return false;
      i_ = j;
      v = kPi;
      return true;
    }
    return number(v);
  }
  bool number(double& v) {
    // Python's literals: digits [. digits] [e [+-] digits] or . digits [...]
    const size_t start = i_;
    size_t j = i_, int_digits = 0, frac_digits = 0;
    while (j < s_.size() && std::isdigit(static_cast<unsigned char>(s_[j]))) ++j, ++int_digits;
    bool is_float = false;
    if (j < s_.size() && s_[j] == '.') {
      is_float = true;
      ++j;
      while (j < s_.size() && std::isdigit(static_cast<unsigned char>(s_[j]))) ++j, ++frac_digits;
    }
    if (int_digits + frac_digits == 0) return false;
    if (j < s_.size() && (s_[j] == 'e' || s_[j] == 'E')) {
      is_float = true;
      ++j;
      if (j < s_.size() && (s_[j] == '+' || s_[j] == '-')) ++j;
      size_t exp_digits = 0;
      while (j < s_.size() && std::isdigit(static_cast<unsigned char>(s_[j]))) ++j, ++exp_digits;
      if (exp_digits == 0) return false;
    }
    if (j < s_.size() && std::isalnum(static_cast<unsigned char>(s_[j]))) return false;  // "2pi": invalid literal
    const std::string literal(s_.substr(start, j - start));
    // Python: leading zeros in a decimal integer literal are a syntax error ("05"; "00" is fine)
    if (!is_float && literal.size() > 1 && literal[0] == '0' && literal.find_first_not_of('0') != std::string::npos)
      return false;
    const auto r = std::from_chars(literal.data(), literal.data() + literal.size(), v);
    if (r.ec == std::errc::result_out_of_range) {  // Python: inf on overflow, 0 on underflow
      static const locale_t c_locale = newlocale(LC_ALL_MASK, "C", nullptr);
      v = strtod_l(literal.c_str(), nullptr, c_locale);
    } else if (r.ec != std::errc()) {
      return false;
    }
    i_ = j;
    return true;
  }

  std::string_view s_;
  size_t i_ = 0;
  int depth_ = 0;
};

}  // namespace

std::optional<double> eval_expression(std::string_view text) { return Expression(text).parse(); }

// ------------------------------------------------------------------------------------------- reading helpers
namespace {

using Node = toml::node;

std::string str_repr(std::string_view s) {
  // Python's repr of a str (printable non-ASCII text kept as it is)
  const bool has_single = s.find('\'') != std::string_view::npos, has_double = s.find('"') != std::string_view::npos;
  const char q = has_single && !has_double ? '"' : '\'';
  std::string out(1, q);
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (ch == '\\') out += "\\\\";
    else if (ch == q) out += std::string("\\") + q;
    else if (ch == '\n') out += "\\n";
    else if (ch == '\r') out += "\\r";
    else if (ch == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      out += b;
    } else out += ch;
  }
  return out + q;
}

std::string describe(const Node* v) {
  if (!v) return "nothing";
  if (auto b = v->as_boolean()) return std::string("the boolean ") + (b->get() ? "true" : "false");
  if (auto i = v->as_integer()) return "the number " + std::to_string(i->get());
  if (auto f = v->as_floating_point()) return "the number " + shortest_repr(f->get());
  if (auto s = v->as_string()) return "the string " + str_repr(s->get());
  if (v->is_table()) return "a table";
  if (auto a = v->as_array()) return "an array of " + std::to_string(a->size());
  if (v->is_date_time()) return "datetime";
  if (v->is_date()) return "date";
  if (v->is_time()) return "time";
  return "a value";
}

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string index(const std::string& path, size_t i) { return path + "[" + std::to_string(i) + "]"; }

size_t edit_distance(std::string_view a, std::string_view b) {
  // optimal string alignment: insertions, deletions, substitutions and swaps of neighbours
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i)
    for (size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

enum class Sign { Any, Positive, NonNegative };

struct Reader {
  std::string source;
  std::string base_dir;  ///< where relative file names (hand.urdf) start; empty: the current directory
  Space space = Space::Planar;  ///< the file's `space`: fixes the dimension of points, vectors and poses
  bool spatial() const { return space == Space::Spatial; }
  int dim() const { return spatial() ? 3 : 2; }

  [[noreturn]] void fail(const std::string& path, const std::string& detail) const {
    throw ScenarioError(source, path, detail);
  }
  /// An error of the core (validate, a constructor) as one of the file: the field it names, under `prefix`.
  template <class F>
  auto core(const std::string& prefix, F&& build) const -> decltype(build()) {
    try {
      return build();
    } catch (const ScenarioError&) {
      throw;
    } catch (const FieldError& e) {
      fail(e.field().empty() ? (prefix.empty() ? "(scenario)" : prefix) : join(prefix, e.field()), e.detail());
    } catch (const std::invalid_argument& e) {
      fail(prefix.empty() ? "(scenario)" : prefix, e.what());
    }
  }

  double number(const Node* v, const std::string& path, Sign sign = Sign::Any) const {
    const std::string expected = sign == Sign::Positive      ? "a positive number"
                                 : sign == Sign::NonNegative ? "a non-negative number"
                                                             : "a number";
    double x = 0.0;
    if (auto s = v ? v->as_string() : nullptr) {
      const auto e = eval_expression(s->get());
      if (!e) fail(path, "expected " + expected + " (or an expression over pi such as \"pi/2\"), got " + describe(v));
      x = *e;
    } else if (auto i = v ? v->as_integer() : nullptr) {
      x = static_cast<double>(i->get());
    } else if (auto f = v ? v->as_floating_point() : nullptr) {
      x = f->get();
    } else {
      fail(path, "expected " + expected + ", got " + describe(v));
    }
    if (!std::isfinite(x)) fail(path, "expected a finite number, got " + shortest_repr(x));
    if (std::abs(x) > kMaxMagnitude)  // docs/decisions.md, "Magnitudes"
      fail(path, "expected a number of magnitude at most " + shortest_repr(kMaxMagnitude) + " (SI units), got " +
                     shortest_repr(x));
    if (sign == Sign::Positive && !(x > 0)) fail(path, "expected a positive number, got " + shortest_repr(x));
    if (sign == Sign::NonNegative && x < 0) fail(path, "expected a non-negative number, got " + shortest_repr(x));
    return x;
  }

  std::int64_t integer(const Node* v, const std::string& path, std::optional<std::int64_t> minimum = std::nullopt,
                       std::int64_t maximum = std::numeric_limits<std::int64_t>::max()) const {
    auto i = v ? v->as_integer() : nullptr;
    if (!i) fail(path, "expected an integer, got " + describe(v));
    const std::int64_t x = i->get();
    if (minimum && x < *minimum) fail(path, "expected an integer >= " + std::to_string(*minimum) + ", got " + std::to_string(x));
    if (x > maximum) fail(path, "expected an integer <= " + std::to_string(maximum) + ", got " + std::to_string(x));
    return x;
  }

  std::string string(const Node* v, const std::string& path, const std::vector<std::string>& choices = {}) const {
    auto s = v ? v->as_string() : nullptr;
    if (!s) fail(path, "expected a string, got " + describe(v));
    const std::string x = s->get();
    if (!choices.empty() && std::find(choices.begin(), choices.end(), x) == choices.end()) {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : ", ") + str_repr(c);
      fail(path, "expected one of " + list + ", got " + str_repr(x));
    }
    return x;
  }

  bool boolean(const Node* v, const std::string& path) const {
    auto b = v ? v->as_boolean() : nullptr;
    if (!b) fail(path, "expected true or false, got " + describe(v));
    return b->get();
  }

  const toml::array& array(const Node* v, const std::string& path, const std::string& what = "an array",
                           size_t min_len = 0) const {
    auto a = v ? v->as_array() : nullptr;
    if (!a) fail(path, "expected " + what + ", got " + describe(v));
    if (a->size() < min_len) {
      if (a->empty())
        fail(path, "expected " + what + " with at least " + std::to_string(min_len) + (min_len == 1 ? " entry" : " entries") +
                       ", got an empty array");
      fail(path, "expected " + what + " with at least " + std::to_string(min_len) + " entries, got " + std::to_string(a->size()));
    }
    return *a;
  }

  Eigen::VectorXd vector(const Node* v, const std::string& path, int dim, Sign sign = Sign::Any) const {
    auto a = v ? v->as_array() : nullptr;
    if (!a || a->size() != static_cast<size_t>(dim))
      fail(path, "expected a vector of " + std::to_string(dim) + " numbers, got " +
                     (a ? std::to_string(a->size()) + " numbers" : describe(v)));
    Eigen::VectorXd out(dim);
    for (int i = 0; i < dim; ++i) out(i) = number(a->get(static_cast<size_t>(i)), index(path, static_cast<size_t>(i)), sign);
    return out;
  }

  Eigen::MatrixXd matrix(const Node* v, const std::string& path, int rows, int cols) const {
    auto a = v ? v->as_array() : nullptr;
    if (!a || a->size() != static_cast<size_t>(rows))
      fail(path, "expected a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix (an array of " +
                     std::to_string(rows) + " rows), got " + describe(v));
    Eigen::MatrixXd out(rows, cols);
    for (int r = 0; r < rows; ++r)
      out.row(r) = vector(a->get(static_cast<size_t>(r)), index(path, static_cast<size_t>(r)), cols).transpose();
    return out;
  }

  std::vector<double> values(const Node* v, const std::string& path) const;
};

Eigen::Vector3d lift(const Eigen::VectorXd& v) { return v.size() == 3 ? Eigen::Vector3d(v) : Eigen::Vector3d(v(0), v(1), 0.0); }

/// One TOML table being read. Its unknown keys are reported when it is opened,
/// before any missing field of it, with the nearest allowed name.
class Table {
 public:
  Table(const Reader& r, const Node* v, std::string path, std::vector<std::string> allowed)
      : r_(r), path_(std::move(path)), allowed_(std::move(allowed)) {
    t_ = v ? v->as_table() : nullptr;
    if (!t_) r_.fail(path_, "expected a table, got " + describe(v));
    const toml::key* first = nullptr;
    for (auto&& [k, node] : *t_) {
      (void)node;
      if (std::find(allowed_.begin(), allowed_.end(), k.str()) != allowed_.end()) continue;
      const auto& a = k.source().begin;
      if (!first || std::make_pair(a.line, a.column) < std::make_pair(first->source().begin.line, first->source().begin.column))
        first = &k;
    }
    if (first) r_.fail(at(std::string(first->str())), unknown_detail(first->str()));
  }

  const std::string& path() const { return path_; }
  std::string at(const std::string& key) const { return join(path_, key); }
  bool has(const std::string& key) const { return t_->contains(key); }
  const Node* get(const std::string& key) const { return t_->get(key); }

  const Node* raw(const std::string& key, const std::string& expected = "a value") const {
    const Node* v = get(key);
    if (!v) r_.fail(at(key), "missing field (expected " + expected + ")");
    return v;
  }
  double number(const std::string& key, Sign sign = Sign::Any) const { return r_.number(raw(key, "a number"), at(key), sign); }
  double number(const std::string& key, double fallback, Sign sign = Sign::Any) const {
    return has(key) ? r_.number(get(key), at(key), sign) : fallback;
  }
  std::int64_t integer(const std::string& key, std::optional<std::int64_t> fallback, std::int64_t minimum,
                       std::int64_t maximum = std::numeric_limits<std::int64_t>::max()) const {
    if (!has(key) && fallback) return *fallback;
    return r_.integer(raw(key, "an integer"), at(key), minimum, maximum);
  }
  std::string string(const std::string& key, const std::string& fallback, const std::vector<std::string>& choices = {}) const {
    return has(key) ? r_.string(get(key), at(key), choices) : fallback;
  }
  bool boolean(const std::string& key, bool fallback) const { return has(key) ? r_.boolean(get(key), at(key)) : fallback; }
  Eigen::VectorXd vector(const std::string& key, int dim) const {
    return r_.vector(raw(key, "a vector of " + std::to_string(dim) + " numbers"), at(key), dim);
  }
  std::optional<Eigen::VectorXd> optional_vector(const std::string& key, int dim) const {
    if (!has(key)) return std::nullopt;
    return r_.vector(get(key), at(key), dim);
  }
  std::optional<Table> table(const std::string& key, std::vector<std::string> allowed, bool required = true) const {
    if (!required && !has(key)) return std::nullopt;
    return Table(r_, raw(key, "a table"), at(key), std::move(allowed));
  }
  std::vector<Table> tables(const std::string& key, const std::string& what, const std::vector<std::string>& allowed) const {
    const toml::array& items = r_.array(raw(key, what), at(key), what, 1);
    std::vector<Table> out;
    for (size_t i = 0; i < items.size(); ++i) out.emplace_back(r_, items.get(i), index(at(key), i), allowed);
    return out;
  }
  std::string exactly_one(const std::vector<std::string>& keys) const {
    std::vector<std::string> present;
    std::string names;
    for (const auto& k : keys) {
      if (has(k)) present.push_back(k);
      names += (names.empty() ? "'" : ", '") + k + "'";
    }
    if (present.empty()) r_.fail(path_.empty() ? "(top level)" : path_, "missing field: expected exactly one of " + names);
    if (present.size() > 1) r_.fail(at(present[1]), "conflicts with '" + present[0] + "': expected exactly one of " + names);
    return present[0];
  }
  void forbid(const std::string& key, const std::string& because) const {
    if (has(key)) r_.fail(at(key), "not allowed here: " + because);
  }

 private:
  std::string unknown_detail(std::string_view key) const {
    // the nearest allowed name within 2 edits, and no further than half its length
    const std::string* best = nullptr;
    size_t best_d = 3;
    for (const auto& a : allowed_) {
      const size_t d = edit_distance(key, a);
      if (d < best_d && 2 * d <= a.size()) best = &a, best_d = d;
    }
    if (best) return "unknown field; did you mean '" + *best + "'?";
    std::vector<std::string> sorted = allowed_;
    std::sort(sorted.begin(), sorted.end());
    std::string list;
    for (const auto& a : sorted) list += (list.empty() ? "" : ", ") + a;
    return "unknown field (expected one of: " + list + ")";
  }

  const Reader& r_;
  const toml::table* t_ = nullptr;
  std::string path_;
  std::vector<std::string> allowed_;
};

std::vector<double> Reader::values(const Node* v, const std::string& path) const {
  if (v && v->is_table()) {
    const Table t(*this, v, path, {"min", "max", "step"});
    const double lo = t.number("min"), hi = t.number("max"), step = t.number("step", Sign::Positive);
    return core(path, [&] { return range_values(lo, hi, step); });
  }
  const toml::array& items = array(v, path, "an array of numbers or a range table {min, max, step}", 1);
  std::vector<double> out;
  for (size_t i = 0; i < items.size(); ++i) out.push_back(number(items.get(i), index(path, i)));
  return out;
}

// ------------------------------------------------------------------------------------------- poses
Pose read_pose(const Reader& r, const Node* v, const std::string& path) {
  const toml::array* a = v ? v->as_array() : nullptr;
  if (a && a->size() == 4 && std::all_of(a->begin(), a->end(), [](const Node& row) { return row.is_array(); })) {
    const Eigen::Matrix4d m = r.matrix(v, path, 4, 4);
    if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-12)
      r.fail(index(path, 3), "expected the last row of a homogeneous matrix to be [0, 0, 0, 1]");
    const Eigen::Matrix3d rot = m.topLeftCorner<3, 3>();
    if ((rot.transpose() * rot - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9 || rot.determinant() < 0)
      r.fail(path, "expected a rotation (orthonormal, det +1) in the 4x4 matrix's top-left 3x3 block");
    if (!r.spatial() && (std::abs(m(2, 3)) > 1e-12 || (rot.col(2) - Eigen::Vector3d::UnitZ()).cwiseAbs().maxCoeff() > 1e-12))
      r.fail(path, "expected a planar pose: no translation along z and z axis unchanged");
    Pose p = Pose::Identity();
    p.matrix() = m;
    return p;
  }
  if (r.spatial()) r.fail(path, "expected a pose as a 4x4 homogeneous matrix, got " + describe(v));
  if (!a || a->size() != 3) r.fail(path, "expected a planar pose [x, y, theta] or a 4x4 matrix, got " + describe(v));
  const Eigen::VectorXd x = r.vector(v, path, 3);
  return planar_pose(x(0), x(1), x(2));
}

// ------------------------------------------------------------------------------------------- sections
const std::vector<std::string> kLinkKeys = {"length", "tip", "mass", "com", "inertia", "lower", "upper", "radius",
                                            "torque_limit"};
// A spatial file's keys are the planar ones and these (a planar file's
// messages list only its own).
std::vector<std::string> keys(const Reader& r, std::vector<std::string> planar, const std::vector<std::string>& spatial) {
  if (r.spatial()) planar.insert(planar.end(), spatial.begin(), spatial.end());
  return planar;
}
const std::vector<std::string> kFingerKeys = {"name", "mount", "links", "tip", "contact", "rest", "urdf", "palm"};
// The keys of a hand of links that a URDF hand (hand.urdf) does not take, and the other way round.
const std::vector<std::string> kLinkHandFingerKeys = {"mount", "links"};
const std::vector<std::string> kUrdfFingerKeys = {"tip", "contact", "rest", "palm"};

bool is_symmetric(const Eigen::Matrix3d& m) {
  return (m - m.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * (1 + m.cwiseAbs().maxCoeff());
}
double min_eigenvalue(const Eigen::Matrix3d& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvalues().minCoeff();
}

Link read_link(const Reader& r, const Table& t) {
  const std::string key = t.exactly_one({"length", "tip"});
  double length = 0.0;
  Eigen::Vector3d tip;
  if (key == "length") {
    length = t.number("length", Sign::Positive);
    tip = Eigen::Vector3d(length, 0.0, 0.0);
  } else {
    const Eigen::VectorXd tip2 = t.vector("tip", r.dim());
    length = tip2.norm();
    if (!(length > 0)) r.fail(t.at("tip"), "expected a non-zero vector (the link's length must be positive)");
    tip = lift(tip2);
  }
  // Lengths are squared and multiplied by masses in M_r and g_r: beyond a
  // kilometre they are a unit mistake, and near 1e154 they overflow.
  constexpr double kMaxLinkLength = 1000.0;
  if (length > kMaxLinkLength)
    r.fail(t.at(key), "expected a link length of at most " + shortest_repr(kMaxLinkLength) + " m, got " + shortest_repr(length));
  const double mass = t.number("mass", Sign::Positive);
  const auto com2 = t.optional_vector("com", r.dim());
  if (com2 && com2->norm() > kMaxLinkLength)
    r.fail(t.at("com"), "expected a centre of mass within " + shortest_repr(kMaxLinkLength) + " m of the joint, got " +
                            shortest_repr(com2->norm()) + " m");
  const Eigen::Vector3d com = com2 ? lift(*com2) : Eigen::Vector3d(tip / 2.0);
  Eigen::Matrix3d inertia;
  const Node* raw = t.get("inertia");
  const std::string at = t.at("inertia");
  if (!raw || (raw->is_string() && raw->as_string()->get() == "rod")) {
    const double i = mass * length * length / 12.0;  // a thin rod along its tip direction, about its centre of mass
    if (key == "length" && !com2) {
      inertia = rod_link(length, mass, 0.0, 0.0).inertia;
    } else {
      const Eigen::Vector3d u = tip / length;
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) inertia(j, k) = i * ((j == k ? 1.0 : 0.0) - u(j) * u(k));
    }
  } else if (raw->is_array()) {
    inertia = r.matrix(raw, at, 3, 3);
    if (!is_symmetric(inertia)) r.fail(at, "expected a symmetric 3x3 matrix");
    if (min_eigenvalue(inertia) < -1e-15) r.fail(at, "expected a positive semi-definite 3x3 matrix");
  } else {
    if (raw->is_string() && !eval_expression(raw->as_string()->get()))
      r.fail(at, "expected \"rod\", a non-negative number (kg m², about the z axis through the centre of mass) or a 3x3 "
                 "matrix, got " + describe(raw));
    const double izz = r.number(raw, at, Sign::NonNegative);
    inertia = Eigen::Vector3d(0.0, 0.0, izz).asDiagonal();
  }
  const double lower = t.number("lower"), upper = t.number("upper");
  if (lower > upper)
    r.fail(t.at("lower"), "expected lower <= upper, got lower " + shortest_repr(lower) + " > upper " + shortest_repr(upper) +
                              " (inverted joint limits)");
  const double radius = t.number("radius", 0.0, Sign::NonNegative);
  const double torque_limit = t.number("torque_limit", std::numeric_limits<double>::infinity(), Sign::Positive);
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  if (t.has("axis")) {
    axis = t.vector("axis", 3);
    if (!(axis.norm() > 1e-12)) r.fail(t.at("axis"), "expected a non-zero vector (the joint axis)");
    axis.normalize();
  }
  return Link{axis, tip, mass, com, inertia, lower, upper, radius, torque_limit};
}

void read_base_segments(const Reader& r, const Table& t, Hand& hand) {
  if (!t.has("base_segments")) return;
  const toml::array& segs = r.array(t.get("base_segments"), t.at("base_segments"), "an array of segments [[x0, y0], [x1, y1]]");
  for (size_t i = 0; i < segs.size(); ++i) {
    const std::string p = index(t.at("base_segments"), i);
    const toml::array* seg = segs.get(i)->as_array();
    if (!seg || seg->size() != 2) r.fail(p, "expected a segment [[x0, y0], [x1, y1]], got " + describe(segs.get(i)));
    const Eigen::VectorXd a = r.vector(seg->get(0), index(p, 0), r.dim());
    hand.base_segments.emplace_back(lift(a), lift(r.vector(seg->get(1), index(p, 1), r.dim())));
  }
}

// package://PKG/rest (docs/scenario-format.md, "URDF hands"): the first
// directory of GRASPOPT_PACKAGE_PATH, then of ROS_PACKAGE_PATH, that is named
// PKG or holds a folder PKG; else, in each install prefix (AMENT_PREFIX_PATH,
// CMAKE_PREFIX_PATH, then /opt/openrobots, /usr/local, /usr), share/PKG (the
// ROS 2 layout) or share/example-robot-data/robots/PKG (example-robot-data's,
// whether from robotpkg, conda or a pip wheel's cmeel.prefix). The file
// inside it is then the loader's to find.
std::string package_file(const Reader& r, const std::string& at, const std::string& name) {
  namespace fs = std::filesystem;
  const std::string rest = name.substr(std::string("package://").size());
  const size_t slash = rest.find('/');
  if (slash == 0 || slash == std::string::npos || slash + 1 == rest.size())
    r.fail(at, "expected package://PACKAGE/path/to/file.urdf, got " + str_repr(name));
  const std::string pkg = rest.substr(0, slash), inside = rest.substr(slash + 1);
  std::string searched;
  // Each directory of a ':'-separated variable, trailing slashes dropped (".../PKG/" is named PKG too).
  const auto directories = [&searched](const char* var) {
    const char* value = std::getenv(var);
    searched += std::string(searched.empty() ? "" : "; ") + var + (value ? " = " + str_repr(value) : " unset");
    std::vector<fs::path> out;
    std::stringstream list(value ? value : "");
    for (std::string dir; std::getline(list, dir, ':');) {
      while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
      if (!dir.empty()) out.emplace_back(dir);
    }
    return out;
  };
  std::error_code ec;
  for (const char* var : {"GRASPOPT_PACKAGE_PATH", "ROS_PACKAGE_PATH"})
    for (const fs::path& d : directories(var)) {
      if (d.filename() == pkg && fs::is_directory(d, ec)) return (d / inside).string();
      if (fs::is_directory(d / pkg, ec)) return (d / pkg / inside).string();
    }
  std::vector<fs::path> prefixes = directories("AMENT_PREFIX_PATH");
  for (const fs::path& d : directories("CMAKE_PREFIX_PATH")) prefixes.push_back(d);
  for (const char* d : {"/opt/openrobots", "/usr/local", "/usr"}) prefixes.emplace_back(d);
  searched += "; share/" + pkg + " and share/example-robot-data/robots/" + pkg +
              " in those prefixes and /opt/openrobots, /usr/local, /usr";
  for (const fs::path& prefix : prefixes)
    for (const fs::path& d : {prefix / "share" / pkg, prefix / "share/example-robot-data/robots" / pkg})
      if (fs::is_directory(d, ec)) return (d / inside).string();
  r.fail(at, "package " + str_repr(pkg) + " not found (searched " + searched +
                 "): install example-robot-data (pip install example-robot-data; graspopt's Python loader then finds "
                 "its robots) or set GRASPOPT_PACKAGE_PATH to a directory that is named " + str_repr(pkg) +
                 " or holds it");
}

const char* const kPlanarIgnoresShapes =
    "the planar step 1 does not use a URDF hand's collision shapes (it would be ignored): only for space = \"spatial\"";

// A file named in the scenario (`hand.urdf`, `hand.srdf`, `hand.fingers[i].urdf`, at `at`): package://
// looked up (package_file), a relative name from the scenario's directory.
std::string scenario_file(const Reader& r, const std::string& at, const std::string& name, const std::string& what) {
  namespace fs = std::filesystem;
  if (name.empty()) r.fail(at, "expected the " + what + " file's name, got an empty string");
  const bool package = name.rfind("package://", 0) == 0;
  fs::path file(package ? package_file(r, at, name) : name);
  if (!package && file.is_relative() && !r.base_dir.empty()) file = fs::path(r.base_dir) / file;
  return file.string();
}

// A URDF finger's `tip`, `name`, `contact` and `rest`.
FingerSpec read_urdf_finger_spec(const Reader& r, const Table& ft) {
  FingerSpec spec;
  spec.tip = r.string(ft.raw("tip", "the tip link's name"), ft.at("tip"));
  if (ft.has("name")) {
    spec.name = r.string(ft.get("name"), ft.at("name"));
    if (spec.name.empty()) r.fail(ft.at("name"), "expected a non-empty name (or leave it out: the tip link's name)");
  }
  if (const auto contact = ft.table("contact", {"centre", "radius", "shape"}, false)) {
    if (contact->has("centre")) spec.contact.centre = contact->vector("centre", 3);
    spec.contact.radius = contact->number("radius", 0.0, Sign::NonNegative);
    if (contact->has("shape")) {  // the tip link's <collision> index, or a <collision> name
      if (!r.spatial()) r.fail(contact->at("shape"), kPlanarIgnoresShapes);
      const Node* v = contact->get("shape");
      if (v->is_string())
        spec.contact.shape = contact->string("shape", "");
      else if (v->is_integer())
        spec.contact.shape = static_cast<int>(contact->integer("shape", std::nullopt, 0, 1 << 20));
      else
        r.fail(contact->at("shape"), "expected the tip link's <collision> index (an integer >= 0, URDF order) or a "
                                     "<collision> element's name (a string), got " + describe(v));
    }
  }
  if (ft.has("rest")) {
    const toml::array& a = r.array(ft.get("rest"), ft.at("rest"),
                                   "an array of joint values (rad; m for a prismatic joint), one per independent joint");
    spec.rest = r.vector(ft.get("rest"), ft.at("rest"), static_cast<int>(a.size()));
  }
  return spec;
}

// The hand of a URDF model: its fingers, after the planar search's conditions on them.
Hand hand_from_model(const Reader& r, const Table& t, const std::vector<Table>& fingers_t, const std::vector<FingerSpec>& specs,
               const std::shared_ptr<const HandModel>& model) {
  for (size_t i = 0; i < fingers_t.size() && !r.spatial(); ++i) {  // the spatial step 1 takes any URDF finger
    const Table& ft = fingers_t[i];
    const Finger& f = model->finger(static_cast<int>(i));
    if (!f.planar())
      r.fail(ft.at("tip"), "finger " + str_repr(f.name()) + " is not planar (every joint revolute and uncoupled, every "
                           "joint axis along the palm's z, every link in its plane z = 0): a URDF hand that is not "
                           "planar needs the spatial problem (space = \"spatial\")");
    const TipContact& c = specs[i].contact;
    if (c.radius != 0.0 || !c.centre.isZero(0.0))
      r.fail(ft.at("contact"), "the planar search puts the tip link's origin on the object: expected centre [0, 0, 0] "
                               "and radius 0 (place the tip link at the fingertip)");
    if (specs[i].rest)
      r.fail(ft.at("rest"), "the planar search's inverse kinematics takes no rest posture yet (it would be ignored)");
  }
  Hand hand;
  hand.fingers = model->fingers();
  hand.urdf = model;
  read_base_segments(r, t, hand);
  return hand;
}

// `[hand] urdf = ..., palm = ...` with `[[hand.fingers]] tip, contact, rest`
// (docs/scenario-format.md, "URDF hands"). The planar search runs such a hand
// only when every finger is planar and touches with its tip link's origin.
Hand read_urdf_hand(const Reader& r, const Table& t, const std::vector<Table>& fingers_t) {
  t.forbid("base", "conflicts with 'hand.urdf': a URDF hand's fingers are placed by its URDF");
  const std::string urdf = scenario_file(r, t.at("urdf"), r.string(t.get("urdf"), t.at("urdf")), "URDF");
  const std::string palm = r.string(t.raw("palm", "the palm link's name"), t.at("palm"));
  std::string srdf;  // optional: the pairs the finger-finger and finger-palm checks skip
  if (t.has("srdf")) {
    if (!r.spatial()) r.fail(t.at("srdf"), kPlanarIgnoresShapes);
    srdf = scenario_file(r, t.at("srdf"), r.string(t.get("srdf"), t.at("srdf")), "SRDF");
  }
  std::vector<FingerSpec> specs;
  for (const Table& ft : fingers_t) {
    for (const std::string& key : kLinkHandFingerKeys)
      ft.forbid(key, "conflicts with 'hand.urdf': a URDF hand's finger is placed by its URDF, from the palm to its 'tip' link");
    for (const char* key : {"urdf", "palm"})
      ft.forbid(key, "conflicts with 'hand.urdf': either the hand names one URDF and its palm, or every finger names "
                     "its own (docs/scenario-format.md, \"A hand of several URDFs\")");
    specs.push_back(read_urdf_finger_spec(r, ft));
  }
  // The URDF loader's errors name the file, the palm or a finger: each becomes the field that asked for it.
  const auto model = r.core("hand", [&]() -> std::shared_ptr<const HandModel> {
    try {
      return std::make_shared<const HandModel>(load_hand(urdf, palm, specs, {}, srdf));
    } catch (const SrdfError& e) {
      r.fail(t.at("srdf"), e.what());
    } catch (const UrdfHandError& e) {
      if (e.part() == UrdfHandError::Part::Palm) r.fail(t.at("palm"), e.what());
      if (e.part() == UrdfHandError::Part::Finger) r.fail(fingers_t.at(e.finger()).at("tip"), e.what());
      r.fail(t.at("urdf"), e.what());
    }
  });
  return hand_from_model(r, t, fingers_t, specs, model);
}

// `[[hand.fingers]] urdf = ..., palm = ..., tip = ..., mount = ...`, [hand] naming no URDF
// (docs/scenario-format.md, "A hand of several URDFs").
Hand read_urdf_fingers_hand(const Reader& r, const Table& t, const std::vector<Table>& fingers_t) {
  const char* const each = "each finger of a hand of several URDFs names its own (hand.fingers[i].urdf, .palm, .mount)";
  t.forbid("base", each);
  t.forbid("palm", each);
  t.forbid("srdf", "not for a hand of several URDFs yet: an SRDF's link names would not say which copy of a URDF "
                   "they mean (docs/decisions.md, \"A hand of several URDFs\")");
  size_t first = 0;  // the first finger naming a URDF
  while (!fingers_t[first].has("urdf")) ++first;
  const std::string mix = fingers_t[first].at("urdf") + " names a URDF, so every finger of the hand must name its own";
  std::vector<UrdfFingerSource> sources;
  std::vector<FingerSpec> specs;
  for (size_t i = 0; i < fingers_t.size(); ++i) {
    const Table& ft = fingers_t[i];
    ft.forbid("links", "a finger of links in a hand of URDF fingers (" + mix + ")");
    if (!ft.has("urdf")) r.fail(ft.at("urdf"), "missing field (expected the URDF file's name: " + mix + ")");
    UrdfFingerSource source;
    source.urdf = scenario_file(r, ft.at("urdf"), r.string(ft.get("urdf"), ft.at("urdf")), "URDF");
    source.palm = r.string(ft.raw("palm", "the link of the finger's URDF its chain starts from"), ft.at("palm"));
    if (ft.has("mount")) source.mount = read_pose(r, ft.get("mount"), ft.at("mount"));
    specs.push_back(read_urdf_finger_spec(r, ft));
    source.tip = specs.back().tip;
    sources.push_back(std::move(source));
  }
  const auto model = r.core("hand", [&]() -> std::shared_ptr<const HandModel> {
    try {
      return std::make_shared<const HandModel>(load_hand(sources, specs));
    } catch (const UrdfHandError& e) {
      const Table& ft = fingers_t.at(static_cast<size_t>(e.finger()));
      if (e.part() == UrdfHandError::Part::Palm) r.fail(ft.at("palm"), e.what());
      if (e.part() == UrdfHandError::Part::Finger) r.fail(ft.at("tip"), e.what());
      r.fail(ft.at("urdf"), e.what());
    }
  });
  return hand_from_model(r, t, fingers_t, specs, model);
}

Hand read_hand(const Reader& r, const Table& t) {
  const std::vector<Table> fingers_t = t.tables("fingers", "an array of finger tables ([[hand.fingers]])", kFingerKeys);
  if (t.has("urdf")) return read_urdf_hand(r, t, fingers_t);
  for (const Table& ft : fingers_t)
    if (ft.has("urdf")) return read_urdf_fingers_hand(r, t, fingers_t);
  t.forbid("palm", "only for a URDF hand ('hand.urdf')");
  t.forbid("srdf", "only for a URDF hand ('hand.urdf')");
  for (const Table& ft : fingers_t)
    for (const std::string& key : kUrdfFingerKeys) ft.forbid(key, "only for a URDF hand ('hand.urdf')");
  const auto base = t.table("base", {"spacing"}, false);
  Hand hand;
  std::optional<SpacedBase> spaced;
  if (base) {
    t.forbid("base_segments", "'hand.base' generates the base segment");
    const double spacing = base->number("spacing", Sign::Positive);
    if (fingers_t.size() < 2) r.fail(base->at("spacing"), "expected at least 2 fingers for a base of joints 'spacing' apart");
    spaced = spaced_base(static_cast<int>(fingers_t.size()), spacing);
    hand.base_segments.push_back(spaced->segment);
  } else {
    read_base_segments(r, t, hand);
  }
  for (size_t i = 0; i < fingers_t.size(); ++i) {
    const Table& ft = fingers_t[i];
    const std::string name = ft.string("name", "finger " + std::to_string(i + 1));
    Pose mount = Pose::Identity();
    if (spaced) {
      ft.forbid("mount", "'hand.base' places the fingers' first joints");
      mount = spaced->mounts[i];
    } else if (ft.has("mount")) {
      mount = read_pose(r, ft.get("mount"), ft.at("mount"));
    }
    std::vector<Link> links;
    for (const Table& lt : ft.tables("links", "an array of link tables ([[hand.fingers.links]])", keys(r, kLinkKeys, {"axis"})))
      links.push_back(read_link(r, lt));
    hand.fingers.push_back(r.core(ft.path(), [&] { return Finger(links, mount, name); }));
  }
  return hand;
}

std::vector<CandidatePoint> read_candidates(const Reader& r, const Table& t, const std::string& shape, double width,
                                            double height, const std::vector<Eigen::Vector3d>& vertices) {
  const std::string what = "an array of {point, normal} tables or a generator table";
  const Node* raw = t.raw("candidates", what);
  const std::string path = t.at("candidates");
  constexpr std::int64_t kMaxPoints = kMaxRangeValues;  // a count that cannot exhaust memory
  if (raw->is_table()) {
    const Table g(r, raw, path, {"per_edge", "vertical_sides", "horizontal_sides"});
    if (g.has("per_edge")) {
      g.forbid("vertical_sides", "'per_edge' already places points on every edge");
      g.forbid("horizontal_sides", "'per_edge' already places points on every edge");
      const auto n = g.integer("per_edge", std::nullopt, 1, kMaxPoints);
      if (n * static_cast<std::int64_t>(vertices.size()) > kMaxPoints)
        r.fail(g.at("per_edge"), "expected at most " + std::to_string(kMaxPoints) + " candidate points in all, got " +
                                     std::to_string(n * static_cast<std::int64_t>(vertices.size())));
      return per_edge_candidates(vertices, static_cast<int>(n));
    }
    if (shape != "rectangle")
      for (const char* k : {"vertical_sides", "horizontal_sides"}) g.forbid(k, "only for a rectangle (use 'per_edge' for a polygon)");
    const auto nv = g.integer("vertical_sides", 0, 0, kMaxPoints), nh = g.integer("horizontal_sides", 0, 0, kMaxPoints);
    if (nv == 0 && nh == 0)
      r.fail(path, "expected a generator: 'vertical_sides = N', 'horizontal_sides = N' or 'per_edge = N' (N >= 1)");
    if (2 * (nv + nh) > kMaxPoints)
      r.fail(path, "expected at most " + std::to_string(kMaxPoints) + " candidate points in all, got " + std::to_string(2 * (nv + nh)));
    return side_candidates(width, height, static_cast<int>(nv), static_cast<int>(nh));
  }
  const toml::array& items = r.array(raw, path, what, 1);
  std::vector<CandidatePoint> out;
  for (size_t i = 0; i < items.size(); ++i) {
    const Table ct(r, items.get(i), index(path, i), {"point", "normal"});
    const Eigen::VectorXd p = ct.vector("point", 2), n = ct.vector("normal", 2);
    if (!(std::hypot(n(0), n(1)) > 1e-12)) r.fail(ct.at("normal"), "expected a non-zero vector (the inward normal)");
    out.push_back({lift(p), lift(n)});
  }
  return out;
}

constexpr double kDefaultG = 9.8;

// A spatial object (docs/scenario-format.md, "Spatial scenarios"): a box,
// cylinder, convex polyhedron or closed mesh, its mass given or from a
// density, its candidates listed or generated on its surface.
// `frame_offset`: where Σ_O's origin (the centre of mass) lies in the frame the file gives the shape in.
Object read_solid_object(const Reader& r, const Table& t, Eigen::Vector3d& frame_offset) {
  namespace fs = std::filesystem;
  const std::string shape = r.string(t.raw("shape", "\"box\", \"cylinder\", \"polyhedron\" or \"mesh\""), t.at("shape"),
                                     {"box", "cylinder", "polyhedron", "mesh"});
  auto only = [&](const std::vector<std::string>& keys, const std::string& owner) {
    for (const char* k : {"size", "radius", "height", "sides", "vertices", "file", "scale"})
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) t.forbid(k, "not a key of shape " + str_repr(owner));
  };
  for (const char* k : {"width", "weight", "g", "inertia"})
    t.forbid(k, "not for a spatial object (its mass comes from 'mass' or 'density', its inertia from its shape)");
  Box box;
  Cylinder cylinder;
  ConvexPolyhedron polyhedron;
  TriangleMesh surface;
  if (shape == "box") {
    only({"size"}, shape);
    box.half_extents = t.vector("size", 3) / 2.0;
    if (!(box.half_extents.minCoeff() > 0)) r.fail(t.at("size"), "expected three positive side lengths");
    surface = surface_mesh(box);
    polyhedron = box_polyhedron(box);
  } else if (shape == "cylinder") {
    only({"radius", "height", "sides"}, shape);
    cylinder.radius = t.number("radius", Sign::Positive);
    cylinder.height = t.number("height", Sign::Positive);
    const auto sides = t.integer("sides", 32, 3, 100000);
    surface = surface_mesh(cylinder, static_cast<int>(sides));
  } else if (shape == "polyhedron") {
    only({"vertices"}, shape);
    const toml::array& items = r.array(t.raw("vertices", "an array of [x, y, z] vertices"), t.at("vertices"),
                                       "an array of [x, y, z] vertices", 4);
    std::vector<Eigen::Vector3d> v;
    for (size_t i = 0; i < items.size(); ++i) v.push_back(r.vector(items.get(i), index(t.at("vertices"), i), 3));
    polyhedron = r.core(t.at("vertices"), [&] { return convex_hull(v); });
    surface = surface_mesh(polyhedron);
  } else {
    only({"file", "scale"}, shape);
    fs::path file(r.string(t.raw("file", "the mesh file's name"), t.at("file")));
    if (file.is_relative() && !r.base_dir.empty()) file = fs::path(r.base_dir) / file;
    const Eigen::Vector3d scale = t.has("scale") ? Eigen::Vector3d(t.vector("scale", 3)) : Eigen::Vector3d::Ones();
    surface = r.core(t.at("file"), [&] {
      TriangleMesh m = load_mesh(file.string(), scale);
      check_closed_mesh(m);
      return m;
    });
  }
  // Σ_O is at the centre of mass: the shape is shifted by its centroid (0 for box and cylinder).
  const std::string key = t.exactly_one({"mass", "density"});
  const double amount = t.number(key, Sign::Positive);
  MassProperties mp = shape == "box"        ? mass_properties(box, 1.0)
                      : shape == "cylinder" ? mass_properties(cylinder, 1.0)
                                            : r.core(t.at("shape"), [&] { return mass_properties(surface, 1.0); });
  mp = key == "mass" ? with_mass(mp, amount) : with_mass(mp, amount * mp.volume);
  if (!(mp.mass <= kMaxMagnitude && mp.inertia.cwiseAbs().maxCoeff() <= kMaxMagnitude))
    r.fail(t.at(key), "expected a mass of at most " + shortest_repr(kMaxMagnitude) + " kg and inertias of at most " +
                          shortest_repr(kMaxMagnitude) + " kg m², got " + shortest_repr(mp.mass) + " kg and " +
                          shortest_repr(mp.inertia.cwiseAbs().maxCoeff()) + " kg m²");
  frame_offset = mp.centroid;
  for (Eigen::Vector3d& v : surface.vertices) v -= mp.centroid;
  for (Eigen::Vector3d& v : polyhedron.vertices) v -= mp.centroid;
  for (PolyhedronFace& f : polyhedron.faces) f.offset -= f.normal.dot(mp.centroid);

  Object o;
  o.surface = surface;
  o.mass = mp.mass;
  o.inertia = mp.inertia;
  o.friction = t.number("friction", Sign::NonNegative);
  const std::string what = "an array of {point, normal} tables or a generator table";
  const Node* raw = t.raw("candidates", what);
  const std::string path = t.at("candidates");
  if (raw->is_table()) {
    const Table g(r, raw, path, {"per_side", "spacing", "around", "along", "cap_spacing"});
    auto not_for = [&](const std::vector<std::string>& keys) {
      for (const std::string& k : keys) g.forbid(k, "not a generator of shape " + str_repr(shape));
    };
    constexpr std::int64_t kMaxPer = 10000;
    // Each generator counts its points before it makes any and refuses more than kMaxCandidatePoints with a
    // FieldError naming its parameter: through r.core, object.candidates.spacing and so on.
    if (shape == "box") {
      not_for({"spacing", "around", "along", "cap_spacing"});
      const auto per_side = static_cast<int>(g.integer("per_side", std::nullopt, 1, kMaxPer));
      o.candidates = r.core(path, [&] { return box_face_candidates(box, per_side); });
    } else if (shape == "cylinder") {
      not_for({"per_side", "spacing"});
      const auto around = static_cast<int>(g.integer("around", std::nullopt, 1, kMaxPer));
      const auto along = static_cast<int>(g.integer("along", std::nullopt, 1, kMaxPer));
      const double cap_spacing = g.number("cap_spacing", 0.0, Sign::NonNegative);
      o.candidates = r.core(path, [&] { return cylinder_candidates(cylinder, around, along, cap_spacing); });
    } else {
      not_for({"per_side", "around", "along", "cap_spacing"});
      const double spacing = g.number("spacing", Sign::Positive);
      o.candidates = r.core(path, [&] {
        return shape == "polyhedron" ? face_lattice_candidates(polyhedron, spacing) : mesh_surface_candidates(surface, spacing);
      });
    }
  } else {
    const toml::array& items = r.array(raw, path, what, 1);
    for (size_t i = 0; i < items.size(); ++i) {
      const Table ct(r, items.get(i), index(path, i), {"point", "normal"});
      const Eigen::Vector3d p = ct.vector("point", 3), n = ct.vector("normal", 3);
      if (!(n.norm() > 1e-12)) r.fail(ct.at("normal"), "expected a non-zero vector (the inward normal)");
      o.candidates.push_back({p, n});  // in Σ_O (the centre of mass)
    }
  }
  return r.core("", [&] {
    normalize_normals(o);
    validate(o);
    return o;
  });
}

Object read_object(const Reader& r, const Table& t, Eigen::Vector3d& frame_offset) {
  frame_offset.setZero();  // a polygon is taken where it is
  if (r.spatial()) return read_solid_object(r, t, frame_offset);
  std::string inferred = "rectangle";
  if (!t.has("shape") && t.exactly_one({"width", "vertices"}) == "vertices") inferred = "polygon";
  const std::string shape = t.string("shape", inferred, {"rectangle", "polygon"});
  double width = 0.0, height = 0.0;
  std::vector<Eigen::Vector3d> vertices;
  if (shape == "rectangle") {
    t.forbid("vertices", "shape is 'rectangle' (give width and height)");
    width = t.number("width", Sign::Positive);
    height = t.number("height", Sign::Positive);
    vertices = {{-width / 2, -height / 2, 0.0}, {width / 2, -height / 2, 0.0}, {width / 2, height / 2, 0.0}, {-width / 2, height / 2, 0.0}};
  } else {
    for (const char* k : {"width", "height"}) t.forbid(k, "shape is 'polygon' (give vertices)");
    const toml::array& items = r.array(t.raw("vertices", "an array of [x, y] vertices"), t.at("vertices"),
                                       "an array of [x, y] vertices (a simple polygon, counter-clockwise)", 3);
    for (size_t i = 0; i < items.size(); ++i) vertices.push_back(lift(r.vector(items.get(i), index(t.at("vertices"), i), 2)));
    const std::string problem = geometry::simple_polygon_problem(vertices);
    if (!problem.empty()) r.fail(t.at("vertices"), "expected a simple polygon listed counter-clockwise: " + problem);
  }
  const std::string key = t.exactly_one({"mass", "weight"});
  const double g = t.number("g", kDefaultG, Sign::Positive);
  double mass = 0.0;
  if (key == "mass") {
    t.forbid("g", "'g' only turns a weight into a mass");
    mass = t.number("mass", Sign::Positive);
  } else {
    mass = t.number("weight", Sign::Positive) / g;
    if (!(mass >= std::numeric_limits<double>::min() && mass <= kMaxMagnitude))  // 5e-324 / g is 0, 1e9 / 1e-9 too much
      r.fail(t.at("weight"), "expected a weight whose mass weight / g is a positive normal number of at most " +
                                 shortest_repr(kMaxMagnitude) + " kg, got mass " + shortest_repr(mass) + " kg");
  }
  const double friction = t.number("friction", Sign::NonNegative);
  std::optional<Eigen::Matrix3d> inertia;
  if (const Node* raw = t.get("inertia")) {
    if (raw->is_array()) {
      inertia = r.matrix(raw, t.at("inertia"), 3, 3);
      if (!is_symmetric(*inertia) || min_eigenvalue(*inertia) <= 0)
        r.fail(t.at("inertia"), "expected a symmetric positive definite 3x3 matrix");
    } else {
      const double izz = r.number(raw, t.at("inertia"), Sign::Positive);
      inertia = Eigen::Vector3d(izz / 2, izz / 2, izz).asDiagonal();
    }
  }
  std::vector<CandidatePoint> candidates = read_candidates(r, t, shape, width, height, vertices);
  return r.core("", [&] {
    Object o;
    if (shape == "rectangle" && !inertia) {
      o = rectangle_object(width, height, mass, friction);
    } else {
      o.vertices = vertices;
      o.mass = mass;
      o.inertia = inertia ? *inertia : polygon_inertia(vertices, mass);
      o.friction = friction;
    }
    o.candidates = std::move(candidates);
    normalize_normals(o);
    validate(o);
    return o;
  });
}

struct Workspace {
  std::vector<Pose> poses;
  Pose reference = Pose::Identity();
  std::optional<Eigen::Vector3d> pivot;
  bool grid = false;
};

Workspace read_workspace(const Reader& r, const Table& t) {
  Workspace w;
  const std::string key = t.exactly_one({"poses", "rotation", "translation"});
  if (r.spatial() && key == "rotation") {
    const auto rt = t.table("rotation", {"axis", "about", "angles"});
    const Eigen::Vector3d axis = rt->vector("axis", 3);
    w.pivot = rt->vector("about", 3);
    const auto angles = r.values(rt->raw("angles", "an array of angles or a range {min, max, step}"), rt->at("angles"));
    w.poses = r.core(rt->at("axis"), [&] { return axis_rotation_workspace(axis, *w.pivot, angles); });
  } else if (r.spatial() && key == "translation") {
    const auto tt = t.table("translation", {"x", "y", "z", "rotation"});
    const auto xs = r.values(tt->raw("x", "an array of x offsets or a range {min, max, step}"), tt->at("x"));
    const auto ys = r.values(tt->raw("y", "an array of y offsets or a range {min, max, step}"), tt->at("y"));
    const auto zs = r.values(tt->raw("z", "an array of z offsets or a range {min, max, step}"), tt->at("z"));
    if (static_cast<double>(xs.size()) * ys.size() * zs.size() > static_cast<double>(kMaxRangeValues))
      r.fail(tt->path(), "expected at most " + std::to_string(kMaxRangeValues) + " poses in all");
    Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
    if (tt->has("rotation")) {
      rot = r.matrix(tt->get("rotation"), tt->at("rotation"), 3, 3);
      if (!(rot.transpose() * rot).isIdentity(1e-9) || rot.determinant() < 0)
        r.fail(tt->at("rotation"), "expected a rotation (orthonormal, det +1)");
    }
    w.poses = translation_grid_workspace(xs, ys, zs, rot);
  } else if (key == "poses") {
    const toml::array& items = r.array(t.raw("poses"), t.at("poses"), "an array of poses [x, y, theta]", 1);
    for (size_t i = 0; i < items.size(); ++i) w.poses.push_back(read_pose(r, items.get(i), index(t.at("poses"), i)));
  } else if (key == "rotation") {
    const auto rt = t.table("rotation", {"about", "angles"});
    w.pivot = lift(rt->vector("about", 2));
    const auto angles = r.values(rt->raw("angles", "an array of angles or a range {min, max, step}"), rt->at("angles"));
    w.poses = rotation_workspace(*w.pivot, angles);
  } else {
    const auto tt = t.table("translation", {"x", "y", "theta"});
    const auto xs = r.values(tt->raw("x", "an array of x offsets or a range {min, max, step}"), tt->at("x"));
    const auto ys = r.values(tt->raw("y", "an array of y offsets or a range {min, max, step}"), tt->at("y"));
    const double theta = tt->number("theta", 0.0);
    w.poses = translation_workspace(xs, ys, theta);
    w.grid = true;
  }
  if (t.has("reference_pose")) w.reference = read_pose(r, t.get("reference_pose"), t.at("reference_pose"));
  return w;
}

// Every pose holds its own copy of a set's vertices: their number over all
// poses, refused before they are made.
void check_set_size(const Reader& r, const std::string& path, std::int64_t vertices, size_t poses) {
  if (static_cast<double>(vertices) * static_cast<double>(poses) > static_cast<double>(kMaxRangeValues))
    r.fail(path, "expected at most " + std::to_string(kMaxRangeValues) + " vertices over all poses, got " +
                     std::to_string(vertices) + " vertices x " + std::to_string(poses) + " poses");
}

std::vector<Eigen::VectorXd> read_vertex_list(const Reader& r, const Node* v, const std::string& path, int D) {
  const toml::array& items = r.array(v, path, "an array of " + std::to_string(D) + "-vectors", 1);
  std::vector<Eigen::VectorXd> out;
  for (size_t i = 0; i < items.size(); ++i) out.push_back(r.vector(items.get(i), index(path, i), D));
  return out;
}

std::vector<std::vector<Eigen::VectorXd>> read_accelerations(const Reader& r, const Table& t, const std::vector<Pose>& poses, int D) {
  const std::string key = t.exactly_one({"vertices", "rotation", "per_pose"});
  if (key == "vertices") {
    const std::vector<Eigen::VectorXd> vertices = read_vertex_list(r, t.raw("vertices"), t.at("vertices"), D);
    check_set_size(r, t.at("vertices"), static_cast<std::int64_t>(vertices.size()), poses.size());
    return std::vector<std::vector<Eigen::VectorXd>>(poses.size(), vertices);
  }
  if (key == "rotation") {
    const auto rt = t.table("rotation", keys(r, {"about", "angular_accelerations"}, {"axis"}));
    const Eigen::Vector3d about = lift(rt->vector("about", r.dim()));
    const std::string what = "an array of angular accelerations (rad/s²)";
    const std::string at = rt->at("angular_accelerations");
    const toml::array& items = r.array(rt->raw("angular_accelerations", what), at, what, 1);
    std::vector<double> alphas;
    check_set_size(r, at, static_cast<std::int64_t>(items.size()), poses.size());
    for (size_t i = 0; i < items.size(); ++i) alphas.push_back(r.number(items.get(i), index(at, i)));
    if (r.spatial()) {
      const Eigen::Vector3d axis = rt->vector("axis", 3);
      if (!(axis.norm() > 1e-12)) r.fail(rt->at("axis"), "expected a non-zero vector (the rotation axis)");
      return axis_rotation_accelerations(poses, axis, about, alphas);
    }
    return rotation_accelerations(poses, about, alphas);
  }
  const std::string at = t.at("per_pose");
  const toml::array& lists = r.array(t.raw("per_pose"), at, "an array (one per pose) of vertex arrays", 1);
  if (lists.size() != poses.size())
    r.fail(at, "expected one vertex array per pose (" + std::to_string(poses.size()) + "), got " + std::to_string(lists.size()));
  std::vector<std::vector<Eigen::VectorXd>> out;
  for (size_t p = 0; p < lists.size(); ++p) out.push_back(read_vertex_list(r, lists.get(p), index(at, p), D));
  return out;
}

std::vector<std::vector<WrenchVertex>> read_wrenches(const Reader& r, const Table& t, size_t n_poses, int D, int d, double mass) {
  const std::string key = t.exactly_one(r.spatial() ? std::vector<std::string>{"vertices", "gravity_cap"}
                                                    : std::vector<std::string>{"vertices", "half_circle"});
  std::optional<Eigen::Vector3d> common;
  if (auto g = t.optional_vector("gravity", d)) common = lift(*g);
  std::vector<WrenchVertex> verts;
  if (key == "gravity_cap") {
    t.forbid("gravity", "'gravity_cap' gives each vertex its gravity");
    const auto ct = t.table("gravity_cap", {"count", "cap_angle", "up", "g"});
    const auto count = ct->integer("count", std::nullopt, 1, kMaxRangeValues);
    check_set_size(r, ct->at("count"), count, n_poses);
    const double cap = ct->number("cap_angle", Sign::NonNegative);
    if (cap > 3.141592653589793) r.fail(ct->at("cap_angle"), "expected an angle in [0, pi]");
    const Eigen::Vector3d up = ct->has("up") ? Eigen::Vector3d(ct->vector("up", 3)) : Eigen::Vector3d::UnitZ();
    if (!(up.norm() > 1e-12)) r.fail(ct->at("up"), "expected a non-zero vector (where the fingers must push)");
    const double g = ct->number("g", kDefaultG, Sign::Positive);
    verts = gravity_cap_wrenches(mass, g, up, cap, static_cast<int>(count));
  } else if (key == "half_circle") {
    const auto ht = t.table("half_circle", {"radius", "count"});
    const double radius = ht->number("radius", Sign::Positive);
    const auto count = ht->integer("count", std::nullopt, 2, kMaxRangeValues);
    check_set_size(r, ht->at("count"), count, n_poses);
    verts = half_circle_wrenches(radius, static_cast<int>(count), mass, common);
  } else {
    const std::string at = t.at("vertices");
    const toml::array& items = r.array(t.raw("vertices"), at,
                                       "an array of " + std::to_string(D) + "-vectors or of {wrench, gravity} tables", 1);
    check_set_size(r, at, static_cast<std::int64_t>(items.size()), n_poses);
    for (size_t i = 0; i < items.size(); ++i) {
      const std::string path = index(at, i);
      Eigen::VectorXd w;
      std::optional<Eigen::Vector3d> g = common;
      if (items.get(i)->is_table()) {
        const Table vt(r, items.get(i), path, {"wrench", "gravity"});
        w = vt.vector("wrench", D);
        if (auto own = vt.optional_vector("gravity", d)) g = lift(*own);
      } else {
        w = r.vector(items.get(i), path, D);
      }
      verts.push_back({w, g ? *g : counteracted_gravity(w, mass)});
    }
  }
  return std::vector<std::vector<WrenchVertex>>(n_poses, verts);
}

// `[required.palm_accelerations] vertices = [[ax, ay(, az)], ...]`: the arm's accelerations of the hand
// (hand frame, m/s²), each combined with every REFS vertex (generators.hpp, with_palm_accelerations).
std::vector<std::vector<WrenchVertex>> read_palm_accelerations(const Reader& r, const Table& t,
                                                               const std::vector<std::vector<WrenchVertex>>& wrenches,
                                                               int D, int d, double mass) {
  const std::string at = t.at("vertices");
  std::vector<Eigen::Vector3d> accelerations;
  for (const Eigen::VectorXd& a : read_vertex_list(r, t.raw("vertices"), at, d)) accelerations.push_back(lift(a));
  const size_t per_pose = wrenches.empty() ? 0 : wrenches.front().size();
  check_set_size(r, at, static_cast<std::int64_t>(per_pose * accelerations.size()), wrenches.size());
  return with_palm_accelerations(wrenches, accelerations, mass, D);
}

SearchSpace read_search(const Reader& r, const Table& t) {
  SearchSpace s;
  const std::string key = t.exactly_one(r.spatial() ? std::vector<std::string>{"bases", "base_x", "palms"}
                                                    : std::vector<std::string>{"bases", "base_x"});
  if (key == "palms") {  // whole palm poses
    for (const char* k : {"base_y", "orientations"}) t.forbid(k, "'palms' gives whole palm poses");
    const toml::array& items = r.array(t.raw("palms"), t.at("palms"), "an array of 4x4 palm poses", 1);
    for (size_t i = 0; i < items.size(); ++i) {
      const Pose p = read_pose(r, items.get(i), index(t.at("palms"), i));
      s.bases.push_back(p.translation());
      s.rotations.push_back(p.linear());
    }
  } else if (key == "bases") {
    t.forbid("base_y", "'bases' lists the base positions");
    const std::string what = r.spatial() ? "an array of [x, y, z] base positions" : "an array of [x, y] base positions";
    const toml::array& items = r.array(t.raw("bases"), t.at("bases"), what, 1);
    for (size_t i = 0; i < items.size(); ++i) s.bases.push_back(lift(r.vector(items.get(i), index(t.at("bases"), i), r.dim())));
  } else {
    if (r.spatial()) r.fail(t.at("base_x"), "only for a planar scenario (give 'bases' or 'palms')");
    const auto bx = r.values(t.raw("base_x"), t.at("base_x"));
    const auto by = r.values(t.raw("base_y", "an array of y positions or a range {min, max, step}"), t.at("base_y"));
    // The grid's product, like each range, is capped before anything is made.
    if (static_cast<double>(bx.size()) * static_cast<double>(by.size()) > static_cast<double>(kMaxRangeValues))
      r.fail("search", "expected at most " + std::to_string(kMaxRangeValues) + " base positions in all, got " +
                           std::to_string(bx.size()) + " x " + std::to_string(by.size()) + " (base_x x base_y)");
    for (double x : bx)
      for (double y : by) s.bases.emplace_back(x, y, 0.0);
    s.grid_nx = static_cast<int>(bx.size());
    s.grid_ny = static_cast<int>(by.size());
  }
  if (t.has("orientations")) {  // every position × every orientation, position outer
    const toml::array& items = r.array(t.get("orientations"), t.at("orientations"), "an array of 3x3 rotations", 1);
    std::vector<Eigen::Matrix3d> rots;
    for (size_t i = 0; i < items.size(); ++i) {
      const Eigen::Matrix3d m = r.matrix(items.get(i), index(t.at("orientations"), i), 3, 3);
      if (!(m.transpose() * m).isIdentity(1e-9) || m.determinant() < 0)
        r.fail(index(t.at("orientations"), i), "expected a rotation (orthonormal, det +1)");
      rots.push_back(m);
    }
    if (static_cast<double>(s.bases.size()) * rots.size() > static_cast<double>(kMaxRangeValues))
      r.fail(t.at("orientations"), "expected at most " + std::to_string(kMaxRangeValues) + " palm placements in all");
    const std::vector<Eigen::Vector3d> positions = std::move(s.bases);
    s.bases.clear();
    for (const Eigen::Vector3d& p : positions)
      for (const Eigen::Matrix3d& m : rots) {
        s.bases.push_back(p);
        s.rotations.push_back(m);
      }
  }
  s.enveloping_tolerance = t.number("enveloping_tolerance", 0.001, Sign::NonNegative);
  s.touch_tolerance = t.number("touch_tolerance", 1e-9, Sign::NonNegative);
  return s;
}

std::optional<Candidate> read_reference(const Reader& r, const std::optional<Table>& t, size_t n_fingers, size_t n_points) {
  if (!t) return std::nullopt;
  Candidate c;
  c.base = lift(t->vector("base", r.dim()));
  const std::string at = t->at("points");
  const toml::array& items = r.array(t->raw("points", "an array of " + std::to_string(n_fingers) + " candidate point indices"),
                                     at, "an array of candidate point indices");
  if (items.size() != n_fingers)
    r.fail(at, "expected one candidate point index per finger (" + std::to_string(n_fingers) + "), got " + std::to_string(items.size()));
  for (size_t i = 0; i < items.size(); ++i) {
    const std::int64_t k = r.integer(items.get(i), index(at, i), 0);
    if (k >= static_cast<std::int64_t>(n_points))
      r.fail(index(at, i), "expected a candidate point index below " + std::to_string(n_points) + ", got " + std::to_string(k));
    if (std::find(c.points.begin(), c.points.end(), k) != c.points.end())
      r.fail(index(at, i), "expected distinct points (one per finger), got " + std::to_string(k) + " twice");
    c.points.push_back(static_cast<int>(k));
  }
  return c;
}

// `[[obstacles]]` (docs/scenario-format.md, "Obstacles"): planar files give
// 2-D points, normals, sizes and poses (a half-plane, a rectangle), and no mesh.
std::vector<Obstacle> read_obstacles(const Reader& r, const Table& top) {
  namespace fs = std::filesystem;
  std::vector<Obstacle> out;
  if (!top.has("obstacles")) return out;
  const std::string what = "an array of [[obstacles]] tables";
  const toml::array& items = r.array(top.get("obstacles"), "obstacles", what);
  for (size_t i = 0; i < items.size(); ++i) {
    const Table t(r, items.get(i), index("obstacles", i), {"shape", "frame", "point", "normal", "size", "pose", "file", "scale"});
    Obstacle o;
    const std::vector<std::string> shapes = r.spatial() ? std::vector<std::string>{"plane", "box", "mesh"}
                                                        : std::vector<std::string>{"plane", "box"};
    const std::string shape =
        r.string(t.raw("shape", r.spatial() ? "\"plane\", \"box\" or \"mesh\"" : "\"plane\" or \"box\""), t.at("shape"),
                 shapes);
    o.frame = t.string("frame", "world", {"world", "object"}) == "world" ? Obstacle::Frame::World : Obstacle::Frame::Object;
    auto only = [&](const std::vector<std::string>& keys) {
      for (const char* k : {"point", "normal", "size", "pose", "file", "scale"})
        if (std::find(keys.begin(), keys.end(), k) == keys.end()) t.forbid(k, "not a key of shape " + str_repr(shape));
    };
    if (shape == "plane") {
      only({"point", "normal"});
      o.kind = Obstacle::Kind::Plane;
      o.point = lift(t.vector("point", r.dim()));
      const Eigen::Vector3d n = lift(t.vector("normal", r.dim()));
      if (!(n.norm() > 1e-12)) r.fail(t.at("normal"), "expected a non-zero vector (the normal pointing to the free side)");
      o.normal = n.normalized();
    } else if (shape == "box") {
      only({"size", "pose"});
      o.kind = Obstacle::Kind::Box;
      const Eigen::VectorXd size = t.vector("size", r.dim());
      if (!(size.minCoeff() > 0)) r.fail(t.at("size"), "expected positive side lengths");
      // A planar box is a rectangle in z = 0: its depth only has to hold that plane.
      o.size = size.size() == 3 ? Eigen::Vector3d(size) : Eigen::Vector3d(size(0), size(1), 1.0);
      if (t.has("pose")) o.pose = read_pose(r, t.get("pose"), t.at("pose"));
    } else {
      only({"file", "scale", "pose"});
      o.kind = Obstacle::Kind::Mesh;
      fs::path file(r.string(t.raw("file", "the mesh file's name"), t.at("file")));
      o.file = file.string();
      if (file.is_relative() && !r.base_dir.empty()) file = fs::path(r.base_dir) / file;
      const Eigen::Vector3d scale = t.has("scale") ? Eigen::Vector3d(t.vector("scale", 3)) : Eigen::Vector3d::Ones();
      if (!(scale.minCoeff() > 0)) r.fail(t.at("scale"), "expected three positive factors");
      o.surface = r.core(t.at("file"), [&] {
        TriangleMesh m = load_mesh(file.string(), scale);
        check_closed_mesh(m);
        return m;
      });
      if (t.has("pose")) o.pose = read_pose(r, t.get("pose"), t.at("pose"));
    }
    out.push_back(std::move(o));
  }
  return out;
}

void read_solver(const std::optional<Table>& t, SolverOptions& opts, Scenario& s) {
  if (!t) return;
  ConeModel& cones = s.cones;
  constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
  opts.threads = static_cast<int>(t->integer("threads", 0, 0, kIntMax));
  opts.epsilon = t->number("epsilon", 1e-9, Sign::NonNegative);
  opts.exhaustive = t->boolean("exhaustive", false);
  opts.subsample = static_cast<long>(t->integer("subsample", 0, 0, std::numeric_limits<long>::max()));
  opts.seed = static_cast<std::uint64_t>(t->integer("seed", 0, 0));
  cones.sides = static_cast<int>(t->integer("cone_sides", 8, 3, kMaxConeSides));
  cones.approximation = t->string("cone_approximation", "inscribed", {"inscribed", "circumscribed"}) == "inscribed"
                            ? ConeApproximation::Inscribed
                            : ConeApproximation::Circumscribed;
  s.objective = t->string("objective", "max_torque", {"max_torque", "max_torque_ratio"}) == "max_torque"
                    ? Objective::MaxTorque
                    : Objective::MaxTorqueRatio;
}

// ------------------------------------------------------------------------------------------- files
std::string utf8_problem(std::string_view s) {
  // the first invalid sequence, in the words of Python's decoder ("" when valid)
  const auto* b = reinterpret_cast<const unsigned char*>(s.data());
  const size_t n = s.size();
  for (size_t i = 0; i < n;) {
    const unsigned c = b[i];
    size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // the range of the second byte
    if (c < 0x80) len = 1;
    else if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c >= 0xE0 && c <= 0xEF) len = 3, lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
    else if (c >= 0xF0 && c <= 0xF4) len = 4, lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
    else return "invalid start byte at byte " + std::to_string(i);
    for (size_t k = 1; k < len; ++k) {
      if (i + k >= n) return "unexpected end of data at byte " + std::to_string(i);
      const unsigned x = b[i + k];
      if (x < (k == 1 ? lo : 0x80) || x > (k == 1 ? hi : 0xBF)) return "invalid continuation byte at byte " + std::to_string(i);
    }
    i += len;
  }
  return "";
}

std::string file_stem(const std::string& path) {
  std::string name = path;
  while (name.size() > 1 && name.back() == '/') name.pop_back();
  const size_t slash = name.rfind('/');
  if (slash != std::string::npos) name = name.substr(slash + 1);
  const size_t dot = name.rfind('.');
  return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

}  // namespace

// ------------------------------------------------------------------------------------------- entry points
LoadedScenario build_scenario(const toml::table& description, const std::string& source, const std::string& default_name,
                              const std::string& base_dir) {
  Reader r{source, base_dir};
  const Table top(r, &description, "",
                  {"format", "name", "space", "hand", "object", "workspace", "required", "search", "reference", "solver",
                   "obstacles"});
  const std::string format = top.string("format", kScenarioFormat);
  if (format != kScenarioFormat) r.fail("format", "expected " + str_repr(kScenarioFormat) + ", got " + str_repr(format));
  LoadedScenario out;
  out.source = source;
  out.description = description;
  Scenario& s = out.scenario;
  s.name = top.string("name", default_name);
  if (s.name.empty()) r.fail("name", "expected a non-empty string");
  s.space = top.string("space", "planar", {"planar", "spatial"}) == "spatial" ? Space::Spatial : Space::Planar;
  r.space = s.space;
  const int D = wrench_dim(s.space), d = point_dim(s.space);
  s.hand = read_hand(r, *top.table("hand", {"fingers", "base", "base_segments", "urdf", "palm", "srdf"}));
  s.object = read_object(r, *top.table("object", keys(r, {"shape", "width", "height", "vertices", "mass", "weight", "g",
                                                           "friction", "inertia", "candidates"},
                                                        {"size", "radius", "sides", "file", "scale", "density"})),
                         out.object_offset);
  if (s.object.candidates.size() < s.hand.fingers.size())
    r.fail("object.candidates", "expected at least one candidate point per finger (" + std::to_string(s.hand.fingers.size()) +
                                    "), got " + std::to_string(s.object.candidates.size()));
  Workspace w = read_workspace(r, *top.table("workspace", {"poses", "rotation", "translation", "reference_pose"}));
  s.poses = std::move(w.poses);
  s.reference_pose = w.reference;
  out.pivot = w.pivot;
  out.translation_grid = w.grid;
  const auto req = top.table("required", {"accelerations", "wrenches", "palm_accelerations"});
  s.sets.accelerations = read_accelerations(r, *req->table("accelerations", {"vertices", "rotation", "per_pose"}), s.poses, D);
  s.sets.wrenches = read_wrenches(r, *req->table("wrenches", keys(r, {"vertices", "half_circle", "gravity"}, {"gravity_cap"})), s.poses.size(), D, d,
                                  s.object.mass);
  if (const auto pa = req->table("palm_accelerations", {"vertices"}, false))
    s.sets.wrenches = read_palm_accelerations(r, *pa, s.sets.wrenches, D, d, s.object.mass);
  s.search = read_search(r, *top.table("search", keys(r, {"bases", "base_x", "base_y", "enveloping_tolerance", "touch_tolerance"},
                                                        {"palms", "orientations"})));
  s.reference = read_reference(r, top.table("reference", {"base", "points"}, false), s.hand.fingers.size(),
                               s.object.candidates.size());
  s.obstacles = read_obstacles(r, top);
  read_solver(top.table("solver", {"threads", "epsilon", "exhaustive", "subsample", "seed", "cone_sides", "cone_approximation",
                                   "objective"},
                        false),
              out.solver, s);
  r.core("", [&] {
    validate(s);
    return 0;
  });
  return out;
}

namespace {

// A bare (possibly dotted) TOML key, spaces around its dots dropped; "" if not one.
std::string bare_key(std::string_view k) {
  std::string out;
  bool word = false, gap = false;
  for (char c : k) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') {
      if (gap && word) return "";
      out += c, word = true, gap = false;
    } else if (c == '.') {
      if (!word) return "";
      out += c, word = false, gap = false;
    } else if (c == ' ' || c == '\t') {
      gap = true;
    } else {
      return "";
    }
  }
  return word ? out : "";
}

// The field a TOML syntax error lies in, from the text (the parser gives
// only a line): the key assigned on that line or last before it, under the
// last table header, arrays of tables indexed as the reader's fields are.
// "" when the line is not under a recognisable key.
std::string field_at_line(std::string_view text, size_t line) {
  std::string table, key;
  std::map<std::string, int> arrays;  // array-of-tables path -> tables seen so far
  size_t pos = 0;
  for (size_t n = 1; n <= line && pos <= text.size(); ++n) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view l = text.substr(pos, end - pos);
    pos = end + 1;
    while (!l.empty() && (l.front() == ' ' || l.front() == '\t')) l.remove_prefix(1);
    if (!l.empty() && l.front() == '[') {
      const bool array = l.size() > 1 && l[1] == '[';
      const size_t close = l.find(']');
      if (close == std::string_view::npos) return "";
      const std::string name = bare_key(l.substr(array ? 2 : 1, close - (array ? 2 : 1)));
      if (name.empty()) return "";
      if (array) {
        ++arrays[name];
        for (auto it = arrays.upper_bound(name); it != arrays.end() && it->first.rfind(name + ".", 0) == 0;)
          it = arrays.erase(it);
      }
      table.clear();
      std::string prefix;
      for (size_t start = 0; start <= name.size();) {
        const size_t dot = std::min(name.find('.', start), name.size());
        prefix += (start ? "." : "") + name.substr(start, dot - start);
        table += (start ? "." : "") + name.substr(start, dot - start);
        const auto it = arrays.find(prefix);
        if (it != arrays.end()) table += "[" + std::to_string(it->second - 1) + "]";
        start = dot + 1;
      }
      key.clear();
      continue;
    }
    const size_t eq = l.find('=');
    if (eq != std::string_view::npos) {
      const std::string k = bare_key(l.substr(0, eq));
      if (!k.empty()) key = k;
    }
  }
  if (key.empty()) return table;
  return table.empty() ? key : table + "." + key;
}

}  // namespace

LoadedScenario parse_scenario(std::string_view text, const std::string& source, const std::string& default_name,
                              const std::string& base_dir) {
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& at = e.source().begin;
    throw ScenarioError(source, field_at_line(text, at.line), "not valid TOML: " + std::string(e.description()) + " (at line " + std::to_string(at.line) +
                                        ", column " + std::to_string(at.column) + ")");
  }
  LoadedScenario out = build_scenario(table, source, default_name, base_dir);
  return out;
}

LoadedScenario load_scenario(const std::string& path) {
  std::string text;
  try {
    text = internal::read_input_file(path, kMaxScenarioFileBytes, "a TOML file");
  } catch (const internal::InputFileError& e) {
    throw ScenarioError(path, "", e.what());
  }
  const std::string bad = utf8_problem(text);
  if (!bad.empty()) throw ScenarioError(path, "", "not UTF-8 text (" + bad + ")");
  // hand.urdf is relative to the scenario file's directory.
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parse_scenario(text, path, file_stem(path), dir.empty() ? "." : dir);
}

}  // namespace graspopt
