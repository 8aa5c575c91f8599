#include "case/units.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>

#include "core/error.hpp"

namespace undex::units {

namespace {

// Exponents of (kg, m, s, K) and a factor to SI.
struct Unit {
  double factor = 1.0;
  std::array<int, 4> dim{0, 0, 0, 0};
  Unit operator*(const Unit& o) const {
    Unit u{factor * o.factor, dim};
    for (int i = 0; i < 4; ++i) u.dim[i] += o.dim[i];
    return u;
  }
  Unit pow(int e) const {
    Unit u{std::pow(factor, e), dim};
    for (int i = 0; i < 4; ++i) u.dim[i] *= e;
    return u;
  }
};

std::array<int, 4> dimsOf(Dimension d) {
  switch (d) {
    case Dimension::Dimensionless:
      return {0, 0, 0, 0};
    case Dimension::Length:
      return {0, 1, 0, 0};
    case Dimension::Time:
      return {0, 0, 1, 0};
    case Dimension::Mass:
      return {1, 0, 0, 0};
    case Dimension::Temperature:
      return {0, 0, 0, 1};
    case Dimension::Pressure:
      return {1, -1, -2, 0};
    case Dimension::Density:
      return {1, -3, 0, 0};
    case Dimension::Velocity:
      return {0, 1, -1, 0};
    case Dimension::SpecificEnergy:
      return {0, 2, -2, 0};
    case Dimension::SpecificHeat:
      return {0, 2, -2, -1};
    case Dimension::Rate:
      return {0, 0, -1, 0};
  }
  return {0, 0, 0, 0};
}

constexpr Dimension kAllDimensions[] = {
    Dimension::Dimensionless,  Dimension::Length,       Dimension::Time,    Dimension::Mass,
    Dimension::Temperature,    Dimension::Pressure,     Dimension::Density, Dimension::Velocity,
    Dimension::SpecificEnergy, Dimension::SpecificHeat, Dimension::Rate};

// Symbols that take SI prefixes, then those that do not. "g" is the gram (kg = k + g).
struct Symbol {
  std::string_view name;
  Unit unit;
  bool prefixable;
};
const Symbol kSymbols[] = {
    {"m", {1.0, {0, 1, 0, 0}}, true},           {"g", {1e-3, {1, 0, 0, 0}}, true},
    {"s", {1.0, {0, 0, 1, 0}}, true},           {"K", {1.0, {0, 0, 0, 1}}, true},
    {"Pa", {1.0, {1, -1, -2, 0}}, true},        {"J", {1.0, {1, 2, -2, 0}}, true},
    {"N", {1.0, {1, 1, -2, 0}}, true},          {"bar", {1e5, {1, -1, -2, 0}}, true},
    {"atm", {101325.0, {1, -1, -2, 0}}, false}, {"psi", {6894.757293168, {1, -1, -2, 0}}, false},
    {"min", {60.0, {0, 0, 1, 0}}, false},
};
struct Prefix {
  std::string_view name;
  double factor;
};
const Prefix kPrefixes[] = {{"T", 1e12},        {"G", 1e9},  {"M", 1e6},  {"k", 1e3},
                            {"c", 1e-2},        {"m", 1e-3}, {"u", 1e-6}, {"\xC2\xB5", 1e-6},
                            {"\xCE\xBC", 1e-6}, {"n", 1e-9}, {"p", 1e-12}};

std::optional<Unit> lookupSymbol(std::string_view s) {
  for (const auto& sym : kSymbols)
    if (s == sym.name) return sym.unit;
  for (const auto& pre : kPrefixes) {
    if (s.size() <= pre.name.size() || s.substr(0, pre.name.size()) != pre.name) continue;
    const std::string_view rest = s.substr(pre.name.size());
    for (const auto& sym : kSymbols)
      if (sym.prefixable && rest == sym.name) return Unit{pre.factor, {0, 0, 0, 0}} * sym.unit;
  }
  return std::nullopt;
}

// Recursive-descent parser of a unit expression; returns nullopt on any syntax problem or
// unknown symbol (the caller reports the whole unit text).
class UnitParser {
 public:
  explicit UnitParser(std::string_view s) : s_(s) {}
  std::optional<Unit> parse() {
    auto u = product();
    skipSpace();
    if (!u || pos_ != s_.size()) return std::nullopt;
    return u;
  }

 private:
  void skipSpace() {
    while (pos_ < s_.size() && s_[pos_] == ' ') ++pos_;
  }
  bool atMultiply() {
    if (pos_ < s_.size() && s_[pos_] == '*') return ++pos_, true;
    if (s_.substr(pos_, 2) == "\xC2\xB7") return pos_ += 2, true;  // '·'
    return false;
  }
  // product := factor ( ('*' | '·' | ' ' | '/') factor )*
  std::optional<Unit> product() {
    skipSpace();
    auto u = factor();
    if (!u) return std::nullopt;
    for (int guard = 0; guard < 64; ++guard) {
      const std::size_t before = pos_;
      skipSpace();
      if (pos_ >= s_.size() || s_[pos_] == ')') return u;
      bool divide = false;
      if (s_[pos_] == '/') {
        divide = true;
        ++pos_;
      } else if (!atMultiply() && pos_ == before) {
        return std::nullopt;  // two symbols with nothing between
      }
      skipSpace();
      auto v = factor();
      if (!v) return std::nullopt;
      u = *u * (divide ? v->pow(-1) : *v);
    }
    return std::nullopt;
  }
  // factor := ( symbol | '(' product ')' ) [ '^' int | '²' | '³' ]
  std::optional<Unit> factor() {
    if (++depth_ > 8) return std::nullopt;
    std::optional<Unit> u;
    if (pos_ < s_.size() && s_[pos_] == '(') {
      ++pos_;
      u = product();
      skipSpace();
      if (!u || pos_ >= s_.size() || s_[pos_] != ')') return std::nullopt;
      ++pos_;
    } else {
      const std::size_t start = pos_;
      while (pos_ < s_.size() && (std::isalpha(static_cast<unsigned char>(s_[pos_])) ||
                                  static_cast<unsigned char>(s_[pos_]) >= 0x80)) {
        if (s_.substr(pos_, 2) == "\xC2\xB7" || s_.substr(pos_, 2) == "\xC2\xB2" ||
            s_.substr(pos_, 2) == "\xC2\xB3")
          break;  // '·', '²', '³' end a symbol
        ++pos_;
      }
      if (pos_ == start) return std::nullopt;
      u = lookupSymbol(s_.substr(start, pos_ - start));
      if (!u) return std::nullopt;
    }
    --depth_;
    if (s_.substr(pos_, 2) == "\xC2\xB2") return pos_ += 2, u->pow(2);
    if (s_.substr(pos_, 2) == "\xC2\xB3") return pos_ += 2, u->pow(3);
    if (pos_ < s_.size() && s_[pos_] == '^') {
      ++pos_;
      int e = 0;
      const auto [ptr, ec] = std::from_chars(s_.data() + pos_, s_.data() + s_.size(), e);
      if (ec != std::errc() || e < -4 || e > 4) return std::nullopt;
      pos_ = static_cast<std::size_t>(ptr - s_.data());
      return u->pow(e);
    }
    return u;
  }
  std::string_view s_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

std::string describe(const std::array<int, 4>& dim) {
  for (Dimension d : kAllDimensions)
    if (dimsOf(d) == dim) return dimensionName(d);
  static const char* base[] = {"kg", "m", "s", "K"};
  std::string s;
  for (int i = 0; i < 4; ++i)
    if (dim[i] != 0)
      s += std::string(s.empty() ? "" : " ") + base[i] + "^" + std::to_string(dim[i]);
  return "a quantity in " + s;
}

std::string expectation(Dimension d) {
  if (d == Dimension::Dimensionless) return "expected a plain number (dimensionless)";
  return "expected " + dimensionName(d) + " (" + exampleUnits(d) + ")";
}

}  // namespace

std::string dimensionName(Dimension d) {
  switch (d) {
    case Dimension::Dimensionless:
      return "a dimensionless number";
    case Dimension::Length:
      return "a length";
    case Dimension::Time:
      return "a time";
    case Dimension::Mass:
      return "a mass";
    case Dimension::Temperature:
      return "a temperature";
    case Dimension::Pressure:
      return "a pressure";
    case Dimension::Density:
      return "a density";
    case Dimension::Velocity:
      return "a velocity";
    case Dimension::SpecificEnergy:
      return "an energy per mass";
    case Dimension::SpecificHeat:
      return "a specific heat";
    case Dimension::Rate:
      return "a rate";
  }
  return "a quantity";
}

std::string exampleUnits(Dimension d) {
  switch (d) {
    case Dimension::Dimensionless:
      return "no unit";
    case Dimension::Length:
      return "m, mm, cm, km";
    case Dimension::Time:
      return "s, ms, us, µs, ns";
    case Dimension::Mass:
      return "kg, g";
    case Dimension::Temperature:
      return "K";
    case Dimension::Pressure:
      return "Pa, kPa, MPa, GPa, bar, atm, J/m^3";
    case Dimension::Density:
      return "kg/m^3, g/cm^3";
    case Dimension::Velocity:
      return "m/s, km/s, mm/us";
    case Dimension::SpecificEnergy:
      return "J/kg, kJ/kg, MJ/kg";
    case Dimension::SpecificHeat:
      return "J/(kg K), J/kg/K";
    case Dimension::Rate:
      return "1/s, /s, s^-1";
  }
  return "";
}

double parseQuantity(const std::string& text, Dimension expected, const std::string& file, int line,
                     const std::string& key) {
  std::string_view s = text;
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  if (begin != end && *begin == '+') ++begin;  // from_chars takes no leading '+'
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || !std::isfinite(value))
    throw InputError(
        file, line, key,
        "'" + text + "' is not a number with a unit; " + expectation(expected) + ", e.g. '" +
            (expected == Dimension::Dimensionless
                 ? "0.3"
                 : "5 " + exampleUnits(expected).substr(0, exampleUnits(expected).find(','))) +
            "'");
  std::string_view unit_text(ptr, static_cast<std::size_t>(end - ptr));
  while (!unit_text.empty() && unit_text.front() == ' ') unit_text.remove_prefix(1);
  if (unit_text.empty()) {
    if (expected == Dimension::Dimensionless) return value;
    throw InputError(file, line, key,
                     "'" + text + "' has no unit; " + expectation(expected) +
                         ", or write a plain number (not a string) for SI");
  }
  // "1/s" style: a leading "1/" is a reciprocal.
  // (Built with append: GCC 12's "(" + std::string raises a false -Wrestrict, GCC bug 105329.)
  std::string expr(unit_text);
  const std::size_t reciprocal =
      expr.size() > 2 && expr[0] == '1' && expr[1] == '/' ? 2 : (expr.size() > 1 && expr[0] == '/');
  if (reciprocal > 0) {
    std::string wrapped;
    wrapped.reserve(expr.size() + 4);
    wrapped.append(1, '(').append(expr, reciprocal, std::string::npos).append(")^-1");
    expr.swap(wrapped);
  }
  const auto unit = UnitParser(expr).parse();
  if (!unit)
    throw InputError(file, line, key,
                     "unknown unit '" + std::string(unit_text) + "' in '" + text + "'; " +
                         expectation(expected));
  if (unit->dim != dimsOf(expected))
    throw InputError(file, line, key,
                     "unit '" + std::string(unit_text) + "' is " + describe(unit->dim) + "; " +
                         expectation(expected));
  const double si = value * unit->factor;
  if (!std::isfinite(si)) throw InputError(file, line, key, "'" + text + "' is out of range");
  return si;
}

}  // namespace undex::units
