#include "case/case_file.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>

#include "case/folder_name.hpp"
#include "case/presets.hpp"
#include "case/units.hpp"
#include "core/error.hpp"
#include "geometry/fill_level.hpp"
#include "geometry/lattice.hpp"

namespace undex {

using units::Dimension;

namespace {

constexpr double kMaxFrames = 100000.0;

int lineOf(const toml::node& n) {
  return static_cast<int>(n.source().begin.line);
}

std::string typeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time of day";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "nothing";
  }
}

std::string join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

std::string quotedList(const std::vector<std::string>& v) {
  std::vector<std::string> q;
  for (const auto& x : v) q.push_back("'" + x + "'");
  return join(q);
}

std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string m = closestMatch(word, candidates);
  return m.empty() ? "" : "; did you mean '" + m + "'?";
}

std::string fmtNum(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string fmtPoint(const Vec2& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g)", p.x(), p.y());
  return buf;
}
// A case-file point as it was given: (x, y) in the plane scenes, (x, y, z) in 3D.
std::string fmtPoint(const Vec3& p, int dims) {
  if (dims == 2) return fmtPoint(xy(p));
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
  return buf;
}
// How many coordinates a point of this scene has.
int pointDims(const Scene& scene) {
  return scene.numerics.geometry == GeometryKind::ThreeD ? 3 : 2;
}

// One TOML table with its dotted path, the keys it may hold, and typed getters that throw
// InputError with file, line and key.
class Reader {
 public:
  Reader(const std::string& file, const toml::table& t, std::string path,
         std::vector<std::string> allowed)
      : file_(file), t_(t), path_(std::move(path)), allowed_(std::move(allowed)) {
    for (auto&& [k, v] : t_) {
      const std::string key(k.str());
      if (std::find(allowed_.begin(), allowed_.end(), key) == allowed_.end())
        throw InputError(file_, ::undex::lineOf(v), keyPath(key),
                         (path_.empty() ? "unknown top-level table or key" : "unknown key") +
                             didYouMean(key, allowed_) + " (allowed here: " + join(allowed_) + ")");
    }
  }

  const std::string& file() const { return file_; }
  int line() const { return static_cast<int>(t_.source().begin.line); }
  std::string keyPath(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  const toml::node* node(std::string_view key) const { return t_.get(key); }
  bool has(std::string_view key) const { return t_.get(key) != nullptr; }
  int lineOf(std::string_view key) const {
    const toml::node* n = node(key);
    return n ? ::undex::lineOf(*n) : line();
  }
  [[noreturn]] void fail(std::string_view key, const std::string& what) const {
    throw InputError(file_, lineOf(key), keyPath(key), what);
  }
  [[noreturn]] void missing(std::string_view key, const std::string& what) const {
    throw InputError(file_, line(), keyPath(key),
                     "missing required key (" + what + ")" +
                         (path_.empty()                          ? std::string()
                          : path_.find('[') != std::string::npos ? " in " + path_
                                                                 : " in [" + path_ + "]"));
  }

  // Numbers: a TOML number (SI) or a string "<number> <unit>".
  std::optional<double> optQuantity(std::string_view key, Dimension dim) const {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    return quantityOf(*n, dim, keyPath(key));
  }
  double quantity(std::string_view key, Dimension dim) const {
    auto v = optQuantity(key, dim);
    if (!v) missing(key, units::dimensionName(dim));
    return *v;
  }
  double quantity(std::string_view key, Dimension dim, double def) const {
    return optQuantity(key, dim).value_or(def);
  }
  double quantityOf(const toml::node& n, Dimension dim, const std::string& key) const {
    if (auto i = n.as_integer()) return static_cast<double>(i->get());
    if (auto f = n.as_floating_point()) {
      const double v = f->get();
      if (!std::isfinite(v))
        throw InputError(file_, ::undex::lineOf(n), key, "expected a finite number");
      return v;
    }
    if (auto s = n.as_string())
      return units::parseQuantity(s->get(), dim, file_, ::undex::lineOf(n), key);
    throw InputError(
        file_, ::undex::lineOf(n), key,
        "expected " + units::dimensionName(dim) +
            (dim == Dimension::Dimensionless
                 ? std::string(" (a number)")
                 : " (a number in SI units or a string such as \"5 " +
                       units::exampleUnits(dim).substr(0, units::exampleUnits(dim).find(',')) +
                       "\")") +
            ", got " + typeName(n));
  }
  // Checked ranges. `what` reads as "must be <what>".
  void require(std::string_view key, bool ok, const std::string& what, double v) const {
    if (ok) return;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    fail(key, "must be " + what + " (got " + buf + " in SI units)");
  }
  std::optional<double> optPositive(std::string_view key, Dimension dim) const {
    auto v = optQuantity(key, dim);
    if (v) require(key, *v > 0.0, "positive", *v);
    return v;
  }
  double positive(std::string_view key, Dimension dim) const {
    const double v = quantity(key, dim);
    require(key, v > 0.0, "positive", v);
    return v;
  }

  std::optional<std::string> optString(std::string_view key) const {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    if (auto s = n->as_string()) return s->get();
    fail(key, "expected a string, got " + typeName(*n));
  }
  std::string string(std::string_view key, const std::string& what) const {
    auto v = optString(key);
    if (!v) missing(key, what);
    return *v;
  }
  // One of `allowed`; `def` when absent (required when def is empty).
  std::string choice(std::string_view key, const std::vector<std::string>& allowed,
                     const std::string& def = "") const {
    auto v = optString(key);
    if (!v) {
      if (def.empty()) missing(key, "one of " + quotedList(allowed));
      return def;
    }
    if (std::find(allowed.begin(), allowed.end(), *v) == allowed.end())
      fail(key, "unknown value '" + *v + "'" + didYouMean(*v, allowed) + " (expected one of " +
                    quotedList(allowed) + ")");
    return *v;
  }
  std::optional<bool> optBool(std::string_view key) const {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    if (auto b = n->as_boolean()) return b->get();
    fail(key, "expected true or false, got " + typeName(*n));
  }
  bool boolean(std::string_view key, bool def) const { return optBool(key).value_or(def); }
  long long integer(std::string_view key, long long def, long long lo, long long hi) const {
    const toml::node* n = node(key);
    if (!n) return def;
    auto i = n->as_integer();
    if (!i) fail(key, "expected an integer, got " + typeName(*n));
    const long long v = i->get();
    if (v < lo || v > hi)
      fail(key, "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + " (got " +
                    std::to_string(v) + ")");
    return v;
  }
  const toml::array* optArray(std::string_view key) const {
    const toml::node* n = node(key);
    if (!n) return nullptr;
    if (auto a = n->as_array()) return a;
    fail(key, "expected an array, got " + typeName(*n));
  }
  const toml::table* optTable(std::string_view key) const {
    const toml::node* n = node(key);
    if (!n) return nullptr;
    if (auto t = n->as_table()) return t;
    fail(key, "expected a table, got " + typeName(*n));
  }
  // [x, y], each a number or a string with a unit.
  Vec2 vec2Of(const toml::node& n, Dimension dim, const std::string& key) const {
    auto a = n.as_array();
    if (!a || a->size() != 2)
      throw InputError(file_, ::undex::lineOf(n), key,
                       "expected a pair [x, y], each " + units::dimensionName(dim) + ", got " +
                           (a ? "an array of " + std::to_string(a->size()) : typeName(n)));
    return Vec2(quantityOf(*a->get(0), dim, key + "[0]"), quantityOf(*a->get(1), dim, key + "[1]"));
  }
  // A point: [x, y] in the plane scenes, [x, y, z] in 3D (dims); z = 0 in the plane.
  Vec3 pointOf(const toml::node& n, Dimension dim, const std::string& key, int dims) const {
    if (dims == 2) return xyz(vec2Of(n, dim, key));
    auto a = n.as_array();
    if (!a || a->size() != 3)
      throw InputError(file_, ::undex::lineOf(n), key,
                       "expected a point [x, y, z] (a 3D scene), each " +
                           units::dimensionName(dim) + ", got " +
                           (a ? "an array of " + std::to_string(a->size()) : typeName(n)));
    return Vec3(quantityOf(*a->get(0), dim, key + "[0]"), quantityOf(*a->get(1), dim, key + "[1]"),
                quantityOf(*a->get(2), dim, key + "[2]"));
  }
  std::optional<Vec3> optPoint(std::string_view key, Dimension dim, int dims) const {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    return pointOf(*n, dim, keyPath(key), dims);
  }
  Vec3 point(std::string_view key, Dimension dim, int dims) const {
    auto v = optPoint(key, dim, dims);
    if (!v)
      missing(key, std::string(dims == 3 ? "a point [x, y, z]" : "a pair [x, y]") + ", each " +
                       units::dimensionName(dim));
    return *v;
  }
  std::optional<Vec2> optVec2(std::string_view key, Dimension dim) const {
    const toml::node* n = node(key);
    if (!n) return std::nullopt;
    return vec2Of(*n, dim, keyPath(key));
  }
  Vec2 vec2(std::string_view key, Dimension dim) const {
    auto v = optVec2(key, dim);
    if (!v) missing(key, "a pair [x, y], each " + units::dimensionName(dim));
    return *v;
  }
  // Exactly one of two synonyms (or neither).
  std::string_view oneOf(std::string_view a, std::string_view b) const {
    if (has(a) && has(b))
      throw InputError(file_, std::max(lineOf(a), lineOf(b)), keyPath(b),
                       "give only one of '" + std::string(a) + "' and '" + std::string(b) + "'");
    return has(b) ? b : a;
  }

 private:
  const std::string& file_;
  const toml::table& t_;
  std::string path_;
  std::vector<std::string> allowed_;
};

// ---------------------------------------------------------------------------------------------
// [case]

struct CaseInfo {
  double end_time_s = 0.0;
  int end_time_line = 0;
  std::optional<double> charge_radius_m;
};

CaseInfo parseCaseTable(const Reader& top, Scene& scene) {
  const toml::table* t = top.optTable("case");
  if (!t)
    throw InputError(top.file(), 0, "case",
                     "missing required table [case] (with at least end_time = \"1.6 ms\")");
  Reader r(top.file(), *t, "case", {"name", "description", "end_time", "charge_radius"});
  CaseInfo info;
  if (auto n = r.optString("name")) {
    // The name becomes the output folder output/<name>: nothing that could leave output/.
    if (auto problem = folderNameProblem(*n))
      r.fail("name", "must be a plain folder name (it names the output folder): " + *problem);
    scene.name = *n;
  } else if (auto problem = folderNameProblem(scene.name)) {
    r.fail("name", "the case file's name '" + scene.name + "' cannot name the output folder: " +
                       *problem + "; give [case] name = \"<folder name>\"");
  }
  (void)r.optString("description");
  info.end_time_s = r.positive("end_time", Dimension::Time);
  info.end_time_line = r.lineOf("end_time");
  info.charge_radius_m = r.optPositive("charge_radius", Dimension::Length);
  return info;
}

// ---------------------------------------------------------------------------------------------
// [numerics]

// Why a point outside the kept part of the model is refused (after its coordinates).
std::string discardedSide(const Scene& scene, const Vec2& p) {
  if (scene.numerics.geometry == GeometryKind::Axisymmetric && p.x() < 0.0)
    return " m has x < 0: in an axisymmetric scene x is the radius r >= 0";
  return " m lies on the discarded side of a symmetry plane";
}

// "x=<value>", "x<=<value>" (both keep x ≤ value: the half models keep x < 0) or "x>=<value>"
// (keeps x ≥ value); y likewise; z in 3D scenes only (dims).
SymmetryPlane parseSymmetry(const Reader& r, const toml::node& n, const std::string& key,
                            int dims) {
  const std::string axes = dims == 3 ? "x, y or z" : "x or y";
  const std::string expected = "expected \"x=<value>\", \"x<=<value>\" or \"x>=<value>\" (" + axes +
                               " for the axis), e.g. \"x=0\"";
  auto s = n.as_string();
  if (!s) throw InputError(r.file(), lineOf(n), key, expected + ", got " + typeName(n));
  const std::string& text = s->get();
  std::size_t i = 0;
  while (i < text.size() && text[i] == ' ') ++i;
  SymmetryPlane pl;
  const char c = i < text.size() ? static_cast<char>(std::tolower(text[i])) : '\0';
  const std::size_t eq = text.find('=', i);
  bool ok = (c == 'x' || c == 'y' || c == 'z') && eq != std::string::npos;
  std::size_t op = eq;
  if (ok && eq > i + 1 && (text[eq - 1] == '<' || text[eq - 1] == '>')) {
    op = eq - 1;
    pl.keep_upper = text[eq - 1] == '>';
  }
  if (ok)
    for (std::size_t k = i + 1; k < op; ++k) ok = ok && text[k] == ' ';
  if (!ok)
    throw InputError(r.file(), lineOf(n), key, "cannot parse plane '" + text + "'; " + expected);
  if (c == 'z' && dims != 3)
    throw InputError(r.file(), lineOf(n), key,
                     "a plane normal to z ('" + text +
                         "') needs a 3D scene (numerics.geometry = \"3d\"); the plane scenes "
                         "have x and y only");
  pl.axis = c == 'x' ? 0 : c == 'y' ? 1 : 2;
  const std::string value = text.substr(eq + 1);
  // A bare number is SI; a number with a unit is a length.
  std::string trimmed = value;
  trimmed.erase(0, trimmed.find_first_not_of(' '));
  try {
    pl.offset_m = units::parseQuantity(trimmed, Dimension::Length, r.file(), lineOf(n), key);
  } catch (const InputError&) {
    try {
      pl.offset_m =
          units::parseQuantity(trimmed, Dimension::Dimensionless, r.file(), lineOf(n), key);
    } catch (const InputError&) {
      throw InputError(r.file(), lineOf(n), key,
                       "cannot parse plane '" + text +
                           "': the offset must be a length, e.g. \"x=0\" or \"x=-0.5 m\"");
    }
  }
  return pl;
}

// Where the case file gave numerics.solid_gradient and solid_kernel (0: not given), for the
// defaults that depend on the materials (settleSolidGradient).
struct SolidGradientChoice {
  int solid_gradient_line = 0;
  int solid_kernel_line = 0;
  int solid_dt_bound_line = 0;
};

SolidGradientChoice parseNumerics(const Reader& top, Scene& scene) {
  SolidGradientChoice choice;
  const toml::table* t = top.optTable("numerics");
  if (!t)
    throw InputError(top.file(), 0, "numerics",
                     "missing required table [numerics] (with at least dx = \"5 mm\")");
  Reader r(top.file(), *t, "numerics",
           {"geometry",
            "rz_axial_force",
            "dx",
            "h_over_dx",
            "kernel",
            "density",
            "density_weighted_stress",
            "pair_precision",
            "pair_kernel",
            "gradient_correction",
            "solid_gradient",
            "solid_kernel",
            "solid_dt_bound",
            "cfl",
            "av_alpha",
            "av_beta",
            "artificial_stress",
            "artificial_stress_n",
            "adaptive_h_max_ratio",
            "symmetry",
            "sort_interval",
            "rebalance_imbalance",
            "skip_quiescent",
            "quiescent_tolerance",
            "skip_dormant",
            "threads",
            "max_steps",
            "dt_floor",
            "energy_drift_limit",
            "domain",
            "domain_margin"});
  Numerics& nm = scene.numerics;
  const std::string geometry =
      r.choice("geometry", {"plane_strain", "axisymmetric", "3d"}, "plane_strain");
  nm.geometry = geometry == "axisymmetric" ? GeometryKind::Axisymmetric
                : geometry == "3d"         ? GeometryKind::ThreeD
                                           : GeometryKind::PlaneStrain;
  // r–z rings beyond 2h of the axis: the compatible axial force or the area-mass one
  // (sph/geometry.hpp, ringRates).
  const std::string axial = r.choice("rz_axial_force", {"compatible", "area"}, "compatible");
  nm.rz_axial_force = axial == "area" ? AxialForce::AreaWeighted : AxialForce::Compatible;
  if (r.has("rz_axial_force") && nm.geometry != GeometryKind::Axisymmetric)
    r.fail("rz_axial_force", "is for geometry = \"axisymmetric\" only");
  nm.dx_m = r.positive("dx", Dimension::Length);
  nm.dx_case_line = r.lineOf("dx");
  nm.h_over_dx = r.quantity("h_over_dx", Dimension::Dimensionless, nm.h_over_dx);
  r.require("h_over_dx", nm.h_over_dx >= 1.0 && nm.h_over_dx <= 3.0, "within [1, 3]", nm.h_over_dx);
  nm.kernel = r.choice("kernel", {"cubic_spline", "wendland_c2"}, "cubic_spline") == "wendland_c2"
                  ? KernelKind::WendlandC2
                  : KernelKind::CubicSpline;
  const std::string density = r.choice("density", {"paper", "paper_volume", "standard"}, "paper");
  nm.density = density == "standard"       ? DensityForm::StandardSumMj
               : density == "paper_volume" ? DensityForm::PaperVolume
                                           : DensityForm::PaperOwnMass;
  nm.density_weighted_stress = r.boolean("density_weighted_stress", nm.density_weighted_stress);
  nm.pair_precision = r.choice("pair_precision", {"float64", "float32"}, "float64") == "float32"
                          ? PairPrecision::Float32
                          : PairPrecision::Float64;
  const std::string pair_kernel = r.choice("pair_kernel", {"auto", "scalar", "vector"}, "auto");
  nm.pair_kernel = pair_kernel == "vector"   ? PairKernel::Vector
                   : pair_kernel == "scalar" ? PairKernel::Scalar
                                             : PairKernel::Auto;
  nm.gradient_correction = r.boolean("gradient_correction", nm.gradient_correction);
  // numerics.solid_gradient and solid_kernel: read here, their defaults settled once the
  // materials are known (settleSolidGradient).
  if (r.has("solid_gradient")) {
    const std::string solid = r.choice("solid_gradient", {"kernel", "linear", "quadratic"});
    nm.solid_gradient = solid == "quadratic" ? SolidGradient::Quadratic
                        : solid == "linear"  ? SolidGradient::Linear
                                             : SolidGradient::Kernel;
    // The conjugate solid force (sph/solid_stress.hpp) is written for the plane and 3D so far:
    // r–z needs its hoop work in the conjugate form.
    if (nm.solid_gradient != SolidGradient::Kernel && nm.geometry == GeometryKind::Axisymmetric)
      r.fail("solid_gradient", "'" + solid +
                                   "' is for plane strain and 3D so far; with geometry = "
                                   "\"axisymmetric\" use \"kernel\"");
    choice.solid_gradient_line = r.lineOf("solid_gradient");
  }
  if (r.has("solid_kernel")) {
    nm.solid_kernel = r.choice("solid_kernel", {"cubic_spline", "wendland_c2"}) == "wendland_c2"
                          ? KernelKind::WendlandC2
                          : KernelKind::CubicSpline;
    choice.solid_kernel_line = r.lineOf("solid_kernel");
  }
  if (r.has("solid_dt_bound")) {
    nm.solid_dt_bound = r.choice("solid_dt_bound", {"row_sum", "two_hop"}) == "two_hop"
                            ? SolidDtBound::TwoHop
                            : SolidDtBound::RowSum;
    choice.solid_dt_bound_line = r.lineOf("solid_dt_bound");
  }
  nm.cfl = r.quantity("cfl", Dimension::Dimensionless, nm.cfl);
  r.require("cfl", nm.cfl > 0.0 && nm.cfl <= 1.0, "within (0, 1]", nm.cfl);
  nm.av_alpha = r.quantity("av_alpha", Dimension::Dimensionless, nm.av_alpha);
  r.require("av_alpha", nm.av_alpha >= 0.0, "non-negative", nm.av_alpha);
  nm.av_beta = r.quantity("av_beta", Dimension::Dimensionless, nm.av_beta);
  r.require("av_beta", nm.av_beta >= 0.0, "non-negative", nm.av_beta);
  nm.artificial_stress_eps =
      r.quantity("artificial_stress", Dimension::Dimensionless, nm.artificial_stress_eps);
  r.require("artificial_stress", nm.artificial_stress_eps >= 0.0 && nm.artificial_stress_eps <= 1.0,
            "within [0, 1]", nm.artificial_stress_eps);
  nm.artificial_stress_n =
      r.quantity("artificial_stress_n", Dimension::Dimensionless, nm.artificial_stress_n);
  r.require("artificial_stress_n", nm.artificial_stress_n > 0.0 && nm.artificial_stress_n <= 16.0,
            "within (0, 16]", nm.artificial_stress_n);
  nm.adaptive_h_max_ratio =
      r.quantity("adaptive_h_max_ratio", Dimension::Dimensionless, nm.adaptive_h_max_ratio);
  r.require("adaptive_h_max_ratio",
            nm.adaptive_h_max_ratio >= 1.0 && nm.adaptive_h_max_ratio <= 10.0, "within [1, 10]",
            nm.adaptive_h_max_ratio);
  nm.sort_interval = static_cast<int>(r.integer("sort_interval", nm.sort_interval, 1, 1000000));
  nm.skip_quiescent = r.boolean("skip_quiescent", nm.skip_quiescent);
  nm.skip_dormant = r.boolean("skip_dormant", nm.skip_dormant);
  nm.quiescent_tolerance =
      r.quantity("quiescent_tolerance", Dimension::Dimensionless, nm.quiescent_tolerance);
  r.require("quiescent_tolerance", nm.quiescent_tolerance >= 0.0 && nm.quiescent_tolerance <= 1e-3,
            "within [0, 1e-3]", nm.quiescent_tolerance);
  nm.threads = static_cast<int>(r.integer("threads", nm.threads, 0, 4096));
  nm.max_steps =
      static_cast<long>(r.integer("max_steps", nm.max_steps, 1, std::numeric_limits<long>::max()));
  nm.dt_floor_s = r.quantity("dt_floor", Dimension::Time, nm.dt_floor_s);
  r.require("dt_floor", nm.dt_floor_s > 0.0, "positive", nm.dt_floor_s);
  nm.rebalance_imbalance =
      r.quantity("rebalance_imbalance", Dimension::Dimensionless, nm.rebalance_imbalance);
  r.require("rebalance_imbalance", nm.rebalance_imbalance >= 1.0, "at least 1",
            nm.rebalance_imbalance);
  nm.energy_drift_limit =
      r.quantity("energy_drift_limit", Dimension::Dimensionless, nm.energy_drift_limit);
  r.require("energy_drift_limit", nm.energy_drift_limit > 0.0, "positive", nm.energy_drift_limit);
  if (const toml::table* d = r.optTable("domain")) {
    Reader dr(r.file(), *d, r.keyPath("domain"), {"min", "max"});
    Domain& dom = scene.domain;
    dom.given = true;
    dom.case_line = r.lineOf("domain");
    const int dims = pointDims(scene);
    dom.min_m = dr.point("min", Dimension::Length, dims);
    dom.max_m = dr.point("max", Dimension::Length, dims);
    if (!(dom.max_m.head(dims).array() > dom.min_m.head(dims).array()).all())
      dr.fail("max", std::string("must exceed min in ") +
                         (dims == 3 ? "x, y and z" : "both x and y") + " (min " +
                         fmtPoint(dom.min_m, dims) + ", max " + fmtPoint(dom.max_m, dims) + ")");
  }
  if (r.has("domain_margin")) {
    if (scene.domain.given)
      r.fail("domain_margin", "give either domain (a fixed box) or domain_margin, not both");
    scene.domain.margin_m = r.quantity("domain_margin", Dimension::Length);
    r.require("domain_margin", scene.domain.margin_m >= 0.0, "non-negative", scene.domain.margin_m);
  }
  nm.symmetry.clear();
  if (const toml::array* a = r.optArray("symmetry")) {
    const int dims = pointDims(scene);
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string key = r.keyPath("symmetry") + "[" + std::to_string(i) + "]";
      SymmetryPlane pl = parseSymmetry(r, *a->get(i), key, dims);
      const char* axis_name = pl.axis == 0 ? "x" : pl.axis == 1 ? "y" : "z";
      for (const SymmetryPlane& q : nm.symmetry) {
        if (q.axis != pl.axis) continue;
        // Two planes on one axis: a slab between them (3D: a plane-strain or thin section), the
        // lower keeping the upper side and the upper the lower.
        if (dims != 3)
          throw InputError(r.file(), lineOf(*a->get(i)), key,
                           std::string("a second symmetry plane normal to ") + axis_name +
                               "; give at most one per axis (two, a slab, in 3D)");
        const SymmetryPlane& lo = q.keep_upper ? q : pl;
        const SymmetryPlane& hi = q.keep_upper ? pl : q;
        if (q.keep_upper == pl.keep_upper || !(hi.offset_m > lo.offset_m))
          throw InputError(
              r.file(), lineOf(*a->get(i)), key,
              std::string("two planes normal to ") + axis_name + " must bound a slab: \"" +
                  axis_name + ">=a\" and \"" + axis_name +
                  "<=b\" with a < b (the first keeps the side above a, the second below b)");
      }
      if (std::count_if(nm.symmetry.begin(), nm.symmetry.end(),
                        [&](const SymmetryPlane& q) { return q.axis == pl.axis; }) >= 2)
        throw InputError(r.file(), lineOf(*a->get(i)), key,
                         std::string("a third symmetry plane normal to ") + axis_name);
      if (nm.geometry == GeometryKind::Axisymmetric && pl.axis == 0)
        throw InputError(
            r.file(), lineOf(*a->get(i)), key,
            "an axisymmetric scene (numerics.geometry = \"axisymmetric\", line " +
                std::to_string(r.lineOf("geometry")) +
                ") has its axis at x = r = 0 as the only plane normal to x; a plane \"x=...\" "
                "cannot be given (a plane z = c is \"y=c\")");
      nm.symmetry.push_back(pl);
    }
  }
  // The r–z axis: a mirror plane at r = 0 that keeps r ≥ 0 (sph/geometry.hpp).
  if (nm.geometry == GeometryKind::Axisymmetric)
    nm.symmetry.insert(nm.symmetry.begin(), SymmetryPlane{0, 0.0, true});
  return choice;
}

// The defaults of numerics.solid_gradient and solid_kernel (SCHEMA.md), once the materials are
// known. A scene with a material with strength, in plane strain or 3D, takes the shell form that
// bends a plate 4 particles thick within 5 % of beam theory (Stability.
// QuadraticSolidGradientBendsThinPlatesLikeBeams): the quadratic solid gradient with Wendland C2
// for the solid's own pairs. r–z keeps the kernel form (the conjugate force has no hoop work
// there yet); a scene without strength has no solid pairs, and the kernel form keeps its ghost
// layer at one support (Simulation::computeRates) instead of two.
void settleSolidGradient(const std::string& file, const SolidGradientChoice& choice, Scene& scene) {
  Numerics& nm = scene.numerics;
  const bool strength = std::any_of(scene.materials.begin(), scene.materials.end(),
                                    [](const Material& m) { return m.hasStrength(); });
  if (!choice.solid_gradient_line && strength && nm.geometry != GeometryKind::Axisymmetric)
    nm.solid_gradient = SolidGradient::Quadratic;
  if (nm.solid_gradient == SolidGradient::Kernel) {
    if (choice.solid_kernel_line)
      throw InputError(
          file, choice.solid_kernel_line, "numerics.solid_kernel",
          std::string("is the kernel of a conjugate solid gradient's pairs: it needs "
                      "solid_gradient = \"quadratic\" or \"linear\"") +
              (choice.solid_gradient_line ? std::string()
               : strength                 ? std::string(" (r–z has the kernel form only)")
                          : std::string(" (the default without a material with strength is "
                                        "\"kernel\")")));
    if (choice.solid_dt_bound_line)
      throw InputError(file, choice.solid_dt_bound_line, "numerics.solid_dt_bound",
                       "is the time-step bound of a conjugate solid gradient's particles: it "
                       "needs solid_gradient = \"quadratic\" or \"linear\"");
    nm.solid_kernel.reset();
  } else if (!nm.solid_kernel) {
    nm.solid_kernel = KernelKind::WendlandC2;
  }
}

// ---------------------------------------------------------------------------------------------
// [materials.<name>]

const std::vector<std::string> kMaterialKeys = {"preset",
                                                "rho0",
                                                "c0",
                                                "s",
                                                "gamma0",
                                                "gamma",
                                                "p_inf",
                                                "A",
                                                "B",
                                                "R1",
                                                "R2",
                                                "omega",
                                                "E0",
                                                "e0",
                                                "D",
                                                "p_cj",
                                                "p_min",
                                                "cavitation_pressure",
                                                "shear_modulus",
                                                "yield",
                                                "jc_A",
                                                "jc_B",
                                                "jc_n",
                                                "jc_C",
                                                "jc_m",
                                                "jc_strain_rate0",
                                                "T_melt",
                                                "T_room",
                                                "c_v",
                                                "thermal_softening",
                                                "strength",
                                                "failure",
                                                "failure_strain",
                                                "D1",
                                                "D2",
                                                "D3",
                                                "D4",
                                                "D5",
                                                "failure_strain_rate0",
                                                "artificial_stress",
                                                "adaptive_h",
                                                "explosive"};

const char* eosName(const eos::Eos& e) {
  switch (e.index()) {
    case 0:
      return "ideal-gas";
    case 1:
      return "stiffened-gas";
    case 2:
      return "Mie-Grüneisen";
    default:
      return "JWL";
  }
}

Material parseMaterial(const std::string& file, const std::string& name, const toml::table& t) {
  Reader r(file, t, "materials." + name, kMaterialKeys);
  const std::string preset = r.string("preset", "a preset name: " + join(materialPresetNames()));
  const auto& names = materialPresetNames();
  if (std::find(names.begin(), names.end(), preset) == names.end())
    r.fail("preset", "unknown material preset '" + preset + "'" + didYouMean(preset, names) +
                         " (known: " + join(names) + ")");
  Material m = materialPreset(preset);
  m.name = name;

  auto* mg = std::get_if<eos::MieGruneisen>(&m.eos);
  auto* jwl = std::get_if<eos::Jwl>(&m.eos);
  auto* ig = std::get_if<eos::IdealGas>(&m.eos);
  auto* sg = std::get_if<eos::StiffenedGas>(&m.eos);
  // EOS-specific keys: an error when they do not apply to the preset's EOS.
  auto eosKey = [&](std::string_view key, bool applies, Dimension dim) -> std::optional<double> {
    if (!r.has(key)) return std::nullopt;
    if (!applies)
      r.fail(key, std::string("does not apply to the ") + eosName(m.eos) + " EOS of preset '" +
                      preset + "'");
    return r.optQuantity(key, dim);
  };
  auto positive = [&](std::string_view key, double v) { r.require(key, v > 0.0, "positive", v); };
  auto nonNegative = [&](std::string_view key, double v) {
    r.require(key, v >= 0.0, "non-negative", v);
  };

  if (auto v = r.optPositive("rho0", Dimension::Density)) {
    m.density0_kg_m3 = *v;
    if (mg) mg->rho0 = *v;
    if (jwl) jwl->rho0 = *v;
  }
  if (auto v = eosKey("c0", mg, Dimension::Velocity)) positive("c0", mg->c0 = *v);
  if (auto v = eosKey("s", mg, Dimension::Dimensionless)) nonNegative("s", mg->s = *v);
  if (auto v = eosKey("gamma0", mg, Dimension::Dimensionless))
    nonNegative("gamma0", mg->gamma0 = *v);
  if (auto v = eosKey("gamma", ig || sg, Dimension::Dimensionless)) {
    r.require("gamma", *v > 1.0, "greater than 1", *v);
    if (ig) ig->gamma = *v;
    if (sg) sg->gamma = *v;
  }
  if (auto v = eosKey("p_inf", sg, Dimension::Pressure)) nonNegative("p_inf", sg->p_inf_pa = *v);
  if (auto v = eosKey("A", jwl, Dimension::Pressure)) nonNegative("A", jwl->A_pa = *v);
  if (auto v = eosKey("B", jwl, Dimension::Pressure)) nonNegative("B", jwl->B_pa = *v);
  if (auto v = eosKey("R1", jwl, Dimension::Dimensionless)) positive("R1", jwl->R1 = *v);
  if (auto v = eosKey("R2", jwl, Dimension::Dimensionless)) positive("R2", jwl->R2 = *v);
  if (auto v = eosKey("omega", jwl, Dimension::Dimensionless)) positive("omega", jwl->omega = *v);
  // Detonation properties: keys of an explosive material (the burn), not of its EOS.
  auto explosiveKey = [&](std::string_view key, Dimension dim) -> std::optional<double> {
    if (!r.has(key)) return std::nullopt;
    if (!m.explosive) r.fail(key, "applies to explosives only; preset '" + preset + "' is not one");
    return r.optQuantity(key, dim);
  };
  if (auto v = explosiveKey("D", Dimension::Velocity)) positive("D", m.detonation_speed_m_s = *v);
  if (auto v = explosiveKey("p_cj", Dimension::Pressure)) positive("p_cj", m.cj_pressure_pa = *v);
  // Initial energy: E0 per volume (JWL convention) or e0 per mass.
  const std::string_view e_key = r.oneOf("E0", "e0");
  if (e_key == "E0") {
    if (auto v = eosKey("E0", jwl, Dimension::Pressure)) {
      nonNegative("E0", *v);
      m.e0_J_kg = *v / m.density0_kg_m3;
    }
  } else if (auto v = r.optQuantity("e0", Dimension::SpecificEnergy)) {
    nonNegative("e0", *v);
    m.e0_J_kg = *v;
  }
  if (jwl) jwl->e0 = m.e0_J_kg;

  // Cavitation / pressure floor: a pressure, or "none" for no floor.
  const std::string_view pm_key = r.oneOf("p_min", "cavitation_pressure");
  if (const toml::node* n = r.node(pm_key)) {
    auto s = n->as_string();
    if (s && (s->get() == "none" || s->get() == "-inf"))
      m.p_min_pa = -std::numeric_limits<double>::infinity();
    else
      m.p_min_pa = r.quantityOf(*n, Dimension::Pressure, r.keyPath(pm_key));
  }

  // Strength.
  if (r.has("strength")) {
    const std::string s =
        r.choice("strength", {"none", "elastic", "elastic_plastic", "johnson_cook"});
    m.strength = s == "none"              ? StrengthModel::None
                 : s == "elastic"         ? StrengthModel::Elastic
                 : s == "elastic_plastic" ? StrengthModel::ElasticPerfectlyPlastic
                                          : StrengthModel::JohnsonCook;
  }
  if (auto v = r.optQuantity("shear_modulus", Dimension::Pressure))
    nonNegative("shear_modulus", m.shear_modulus_pa = *v);
  if (auto v = r.optQuantity("yield", Dimension::Pressure)) nonNegative("yield", m.yield_pa = *v);
  if (auto v = r.optQuantity("jc_A", Dimension::Pressure)) positive("jc_A", m.jc.A_pa = *v);
  if (auto v = r.optQuantity("jc_B", Dimension::Pressure)) nonNegative("jc_B", m.jc.B_pa = *v);
  if (auto v = r.optQuantity("jc_n", Dimension::Dimensionless)) positive("jc_n", m.jc.n = *v);
  if (auto v = r.optQuantity("jc_C", Dimension::Dimensionless)) nonNegative("jc_C", m.jc.C = *v);
  if (auto v = r.optQuantity("jc_m", Dimension::Dimensionless)) positive("jc_m", m.jc.m = *v);
  if (auto v = r.optQuantity("jc_strain_rate0", Dimension::Rate))
    positive("jc_strain_rate0", m.jc.strain_rate0 = *v);
  if (auto v = r.optQuantity("T_room", Dimension::Temperature))
    positive("T_room", m.jc.T_room_K = *v);
  if (auto v = r.optQuantity("T_melt", Dimension::Temperature)) {
    m.jc.T_melt_K = *v;
    r.require("T_melt", *v > m.jc.T_room_K, "above T_room", *v);
  }
  if (auto v = r.optQuantity("c_v", Dimension::SpecificHeat))
    positive("c_v", m.heat_capacity_J_kgK = *v);
  m.jc.thermal_softening = r.boolean("thermal_softening", m.jc.thermal_softening);
  if (m.hasStrength() && !(m.shear_modulus_pa > 0.0))
    throw InputError(file, r.lineOf(r.has("shear_modulus") ? "shear_modulus" : "strength"),
                     r.keyPath("shear_modulus"),
                     "a material with strength needs a positive shear_modulus");
  if (m.strength == StrengthModel::ElasticPerfectlyPlastic && !(m.yield_pa > 0.0))
    throw InputError(file, r.lineOf(r.has("yield") ? "yield" : "strength"), r.keyPath("yield"),
                     "strength 'elastic_plastic' needs a positive yield stress");

  // Failure.
  if (r.has("failure")) {
    const std::string f = r.choice("failure", {"none", "plastic_strain", "johnson_cook"});
    m.failure.model = f == "none"             ? failure::Model::None
                      : f == "plastic_strain" ? failure::Model::PlasticStrain
                                              : failure::Model::JohnsonCookDamage;
  }
  if (auto v = r.optQuantity("failure_strain", Dimension::Dimensionless))
    positive("failure_strain", m.failure.plastic_strain_limit = *v);
  const char* d_keys[] = {"D1", "D2", "D3", "D4", "D5"};
  double* d_vals[] = {&m.failure.D1, &m.failure.D2, &m.failure.D3, &m.failure.D4, &m.failure.D5};
  for (int i = 0; i < 5; ++i)
    if (auto v = r.optQuantity(d_keys[i], Dimension::Dimensionless)) *d_vals[i] = *v;
  if (auto v = r.optQuantity("failure_strain_rate0", Dimension::Rate))
    positive("failure_strain_rate0", m.failure.strain_rate0 = *v);
  if (m.failure.model != failure::Model::None &&
      !(m.strength == StrengthModel::JohnsonCook ||
        m.strength == StrengthModel::ElasticPerfectlyPlastic))
    throw InputError(file, r.lineOf(r.has("failure") ? "failure" : "strength"),
                     r.keyPath("failure"),
                     "failure needs plastic strain: use strength 'johnson_cook' or "
                     "'elastic_plastic', or failure = \"none\"");

  m.artificial_stress = r.boolean("artificial_stress", m.artificial_stress);
  m.adaptive_h = r.boolean("adaptive_h", m.adaptive_h);
  m.explosive = r.boolean("explosive", m.explosive);
  if (m.explosive && !jwl) r.fail("explosive", "only a JWL material (preset 'tnt') can detonate");
  return m;
}

void parseMaterials(const Reader& top, Scene& scene) {
  const toml::table* t = top.optTable("materials");
  if (!t || t->empty())
    throw InputError(top.file(), t ? static_cast<int>(t->source().begin.line) : 0, "materials",
                     "missing [materials.<name>] tables (e.g. [materials.water] preset = "
                     "\"water\")");
  // In the order they appear in the file.
  std::vector<std::pair<std::string, const toml::node*>> entries;
  for (auto&& [k, v] : *t) entries.emplace_back(std::string(k.str()), &v);
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    return lineOf(*a.second) < lineOf(*b.second);
  });
  for (const auto& [name, node] : entries) {
    auto mt = node->as_table();
    if (!mt)
      throw InputError(top.file(), lineOf(*node), "materials." + name,
                       "expected a table [materials." + name + "], got " + typeName(*node));
    scene.materials.push_back(parseMaterial(top.file(), name, *mt));
  }
}

// ---------------------------------------------------------------------------------------------
// [[bodies]]

const std::vector<std::string> kShapeKeys = {"shape",        "center",    "radius", "outer_radius",
                                             "inner_radius", "thickness", "min",    "max",
                                             "axis",         "span"};

// The radii of a round shape: `radius` (solid) or `outer_radius` with `inner_radius` or
// `thickness` (an annulus; in 3D a spherical shell or a pipe).
void parseRadii(const Reader& r, Shape& s, bool hollow) {
  if (!hollow) {
    s.radius_m = r.positive("radius", Dimension::Length);
    return;
  }
  s.radius_m = r.positive("outer_radius", Dimension::Length);
  const std::string_view k = r.oneOf("inner_radius", "thickness");
  if (!r.has(k)) r.missing("inner_radius", "a length; or give thickness");
  if (k == "thickness") {
    const double t = r.positive("thickness", Dimension::Length);
    r.require("thickness", t < s.radius_m, "smaller than outer_radius", t);
    s.inner_radius_m = s.radius_m - t;
  } else {
    s.inner_radius_m = r.quantity("inner_radius", Dimension::Length);
    r.require("inner_radius", s.inner_radius_m >= 0.0, "non-negative", s.inner_radius_m);
    if (!(s.inner_radius_m < s.radius_m))
      r.fail("inner_radius", "must be smaller than outer_radius (inner " +
                                 fmtNum(s.inner_radius_m) + " m, outer " + fmtNum(s.radius_m) +
                                 " m)");
  }
}

// A shape of a scene whose points have `dims` coordinates: disk, annulus, rectangle in the plane
// scenes; sphere, box, cylinder (solid, or hollow: a spherical shell, a pipe) in 3D.
Shape parseShape(const Reader& r, int dims) {
  const std::vector<std::string> plane = {"disk", "annulus", "rectangle"};
  const std::vector<std::string> solid = {"sphere", "box", "cylinder"};
  std::vector<std::string> all = plane;
  all.insert(all.end(), solid.begin(), solid.end());
  const std::string kind = r.choice("shape", all);
  const bool is_solid = std::find(solid.begin(), solid.end(), kind) != solid.end();
  if (dims == 3 && !is_solid)
    r.fail("shape", "'" + kind +
                        "' is a plane shape; a 3D scene (numerics.geometry = \"3d\") is built "
                        "from " +
                        join(solid) +
                        (kind == "rectangle" ? std::string(" (a rectangle's 3D kin is a box)")
                                             : std::string(" (a disk or annulus extruded along z "
                                                           "is a cylinder with axis = \"z\")")));
  if (dims == 2 && is_solid)
    r.fail("shape", "'" + kind + "' is a 3D shape; this scene is " +
                        "plane strain or axisymmetric (shapes " + join(plane) +
                        "); for 3D set numerics.geometry = \"3d\"");
  // Hollow spheres and cylinders: outer_radius with inner_radius or thickness.
  const bool hollow = kind == "annulus" || (is_solid && kind != "box" && !r.has("radius"));
  std::vector<std::string> applies;
  if (kind == "disk")
    applies = {"center", "radius"};
  else if (kind == "annulus")
    applies = {"center", "outer_radius", "inner_radius", "thickness"};
  else if (kind == "rectangle" || kind == "box")
    applies = {"min", "max"};
  else if (kind == "sphere")
    applies = {"center", "radius", "outer_radius", "inner_radius", "thickness"};
  else
    applies = {"center", "radius", "outer_radius", "inner_radius", "thickness", "axis", "span"};
  for (const std::string& k : kShapeKeys) {
    if (k == "shape" || !r.has(k)) continue;
    if (std::find(applies.begin(), applies.end(), k) == applies.end())
      r.fail(k, "does not apply to shape '" + kind + "' (its keys: " + join(applies) + ")");
  }
  if (is_solid && kind != "box" && r.has("radius") &&
      (r.has("outer_radius") || r.has("inner_radius") || r.has("thickness")))
    r.fail("radius",
           "give radius (solid) or outer_radius with inner_radius or thickness "
           "(hollow), not both");
  Shape s;
  if (kind == "rectangle" || kind == "box") {
    s.kind = kind == "box" ? Shape::Kind::Box : Shape::Kind::Rectangle;
    s.min_m = r.point("min", Dimension::Length, dims);
    s.max_m = r.point("max", Dimension::Length, dims);
    if (!(s.max_m.head(dims).array() > s.min_m.head(dims).array()).all())
      r.fail("max", std::string("must exceed min in ") +
                        (dims == 3 ? "x, y and z" : "both x and y") + " (min " +
                        fmtPoint(s.min_m, dims) + ", max " + fmtPoint(s.max_m, dims) + ")");
    return s;
  }
  s.kind = kind == "disk"      ? Shape::Kind::Disk
           : kind == "annulus" ? Shape::Kind::Annulus
           : kind == "sphere"  ? Shape::Kind::Sphere
                               : Shape::Kind::Cylinder;
  s.center_m = r.optPoint("center", Dimension::Length, dims).value_or(Vec3::Zero());
  parseRadii(r, s, hollow);
  if (s.kind == Shape::Kind::Cylinder) {
    const std::string axis = r.choice("axis", {"x", "y", "z"}, "z");
    s.axis = axis == "x" ? 0 : axis == "y" ? 1 : 2;
    const toml::node* n = r.node("span");
    if (!n) r.missing("span", "[low, high]: the cylinder's extent along its axis, lengths");
    const Vec2 span = r.vec2Of(*n, Dimension::Length, r.keyPath("span"));
    if (!(span.y() > span.x())) r.fail("span", "expected [low, high] with high > low");
    s.axis_min_m = span.x(), s.axis_max_m = span.y();
  }
  return s;
}

std::string shapeName(Shape::Kind k) {
  switch (k) {
    case Shape::Kind::Disk:
      return "disk";
    case Shape::Kind::Annulus:
      return "annulus";
    case Shape::Kind::Rectangle:
      return "rectangle";
    case Shape::Kind::Sphere:
      return "sphere";
    case Shape::Kind::Box:
      return "box";
    case Shape::Kind::Cylinder:
      return "cylinder";
  }
  return "shape";
}

// `fill = {fraction = f, reading = "..."}`: the interlayer fill of an annulus body, applied to it
// (geometry/fill_level.hpp applyFill) once its holes and trims are known.
void parseFill(const Reader& r, const Scene& scene, Body& b) {
  if (r.has("fill_below_y"))
    throw InputError(r.file(), std::max(r.lineOf("fill"), r.lineOf("fill_below_y")),
                     r.keyPath("fill"),
                     "give only one of 'fill' (a fraction) and 'fill_below_y' (a level)");
  const toml::table* t = r.node("fill")->as_table();
  if (!t)
    r.fail("fill",
           "expected an inline table {fraction = <0..1>, reading = \"whole_gap\" | "
           "\"modelled\" | \"layer_inner\" | \"layer_outer\"}");
  const Reader fr(r.file(), *t, r.keyPath("fill"), {"fraction", "reading"});
  if (b.add[0].kind != Shape::Kind::Annulus)
    r.fail("fill", "needs shape = \"annulus\" (the gap it fills); this body is a " +
                       shapeName(b.add[0].kind) + " (use fill_below_y for a level on any shape)");
  if (scene.numerics.geometry != GeometryKind::PlaneStrain)
    r.fail("fill",
           "is for plane strain: in an axisymmetric scene a fraction of the section's area is "
           "not a fraction of the shell's volume (use fill_below_y for a level)");
  Body::Fill f;
  if (!fr.has("fraction")) fr.missing("fraction", "a number in (0, 1]");
  f.fraction = fr.quantity("fraction", Dimension::Dimensionless);
  if (f.fraction == 0.0)
    fr.fail("fraction", "0 leaves the body without particles; for an empty gap leave the body out");
  fr.require("fraction", f.fraction > 0.0 && f.fraction <= 1.0,
             "a fraction within (0, 1] (0.25 for 25 %)", f.fraction);
  const std::string reading =
      fr.choice("reading", {"whole_gap", "modelled", "layer_inner", "layer_outer"});
  f.reading = reading == "whole_gap"     ? Body::Fill::Reading::WholeGap
              : reading == "modelled"    ? Body::Fill::Reading::Modelled
              : reading == "layer_inner" ? Body::Fill::Reading::LayerInner
                                         : Body::Fill::Reading::LayerOuter;
  b.fill = f;
  applyFill(b, scene.numerics.symmetry);
}

void parseBodies(const Reader& top, Scene& scene) {
  const toml::node* n = top.node("bodies");
  if (!n) throw InputError(top.file(), 0, "bodies", "missing [[bodies]]: a scene needs a body");
  auto a = n->as_array();
  if (!a || !a->is_array_of_tables() || a->empty())
    throw InputError(top.file(), lineOf(*n), "bodies",
                     "expected an array of tables [[bodies]], got " + typeName(*n));
  std::vector<std::string> material_names;
  for (const Material& m : scene.materials) material_names.push_back(m.name);
  std::vector<std::string> body_names;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table& t = *a->get(i)->as_table();
    const std::string path = "bodies[" + std::to_string(i) + "]";
    std::vector<std::string> keys = kShapeKeys;
    keys.insert(keys.begin(), {"name", "material"});
    keys.insert(keys.end(), {"subtract", "subtract_bodies", "within", "fill_below_y", "fill",
                             "velocity", "lattice"});
    Reader r(top.file(), t, path, keys);
    Body b;
    b.case_line = r.line();
    b.name = r.string("name", "a string naming the body");
    if (b.name.empty()) r.fail("name", "must not be empty");
    if (std::find(body_names.begin(), body_names.end(), b.name) != body_names.end())
      r.fail("name", "a second body named '" + b.name + "'; body names must be unique");
    const std::string mat = r.string("material", "the name of a [materials.<name>] table");
    const auto it = std::find(material_names.begin(), material_names.end(), mat);
    if (it == material_names.end())
      r.fail("material", "unknown material '" + mat + "'" + didYouMean(mat, material_names) +
                             " (defined: " + join(material_names) + ")");
    b.material = static_cast<int>(it - material_names.begin());
    b.add.push_back(parseShape(r, pointDims(scene)));
    b.lattice = r.choice("lattice", {"square", "polar"}, "square") == "polar"
                    ? Body::Lattice::Polar
                    : Body::Lattice::Square;
    if (b.lattice == Body::Lattice::Polar &&
        !(b.add[0].kind == Shape::Kind::Disk || b.add[0].kind == Shape::Kind::Annulus ||
          b.add[0].kind == Shape::Kind::Cylinder))
      r.fail("lattice",
             "a polar lattice needs shape 'disk' or 'annulus' (3D: 'cylinder', its rings in "
             "layers along the axis)");
    // Inline-table shape lists: holes (`subtract`) and the trim region (`within`).
    for (auto [key, list] : {std::pair{"subtract", &b.subtract}, std::pair{"within", &b.within}}) {
      const toml::array* arr = r.optArray(key);
      if (!arr) continue;
      for (std::size_t k = 0; k < arr->size(); ++k) {
        const std::string sk = r.keyPath(key) + "[" + std::to_string(k) + "]";
        auto st = arr->get(k)->as_table();
        if (!st)
          throw InputError(
              top.file(), lineOf(*arr->get(k)), sk,
              "expected an inline table {shape = ..., ...}, got " + typeName(*arr->get(k)));
        Reader sr(top.file(), *st, sk, kShapeKeys);
        list->push_back(parseShape(sr, pointDims(scene)));
      }
    }
    if (const toml::array* sb = r.optArray("subtract_bodies")) {
      for (std::size_t k = 0; k < sb->size(); ++k) {
        const toml::node& e = *sb->get(k);
        const std::string sk = r.keyPath("subtract_bodies") + "[" + std::to_string(k) + "]";
        auto s = e.as_string();
        if (!s)
          throw InputError(top.file(), lineOf(e), sk,
                           "expected the name of an earlier body, got " + typeName(e));
        const std::string& target = s->get();
        const auto bt = std::find(body_names.begin(), body_names.end(), target);
        if (bt == body_names.end())
          throw InputError(top.file(), lineOf(e), sk,
                           "unknown body '" + target + "'" +
                               (target == b.name ? std::string(" (a body cannot subtract itself)")
                                                 : didYouMean(target, body_names)) +
                               " (subtract_bodies names bodies defined earlier in the file: " +
                               (body_names.empty() ? "none" : join(body_names)) + ")");
        // The named body's outline (its add shapes) is removed from this one.
        const Body& other = scene.bodies[static_cast<std::size_t>(bt - body_names.begin())];
        b.subtract.insert(b.subtract.end(), other.add.begin(), other.add.end());
      }
    }
    b.fill_below_y_m = r.optQuantity("fill_below_y", Dimension::Length);
    if (r.has("fill")) parseFill(r, scene, b);
    b.initial_velocity_m_s =
        r.optPoint("velocity", Dimension::Velocity, pointDims(scene)).value_or(Vec3::Zero());
    body_names.push_back(b.name);
    scene.bodies.push_back(std::move(b));
  }
}

// ---------------------------------------------------------------------------------------------
// [detonation], [[probes]], [output]

void parseDetonation(const Reader& top, Scene& scene) {
  const toml::table* t = top.optTable("detonation");
  if (!t) return;  // mode none
  Reader r(top.file(), *t, "detonation", {"mode", "point", "burn_width"});
  const std::string mode = r.choice("mode", {"programmed", "instantaneous", "none"}, "programmed");
  Detonation& d = scene.detonation;
  d.mode = mode == "none"            ? Detonation::Mode::None
           : mode == "instantaneous" ? Detonation::Mode::Instantaneous
                                     : Detonation::Mode::Programmed;
  d.burn_width_h = r.quantity("burn_width", Dimension::Dimensionless, d.burn_width_h);
  r.require("burn_width", d.burn_width_h > 0.0 && d.burn_width_h <= 100.0, "within (0, 100]",
            d.burn_width_h);
  if (d.mode == Detonation::Mode::None) {
    d.point_m = r.optPoint("point", Dimension::Length, pointDims(scene)).value_or(Vec3::Zero());
    return;
  }
  const int dims = pointDims(scene);
  d.point_m = r.point("point", Dimension::Length, dims);
  std::vector<std::string> explosive;
  bool inside = false;
  for (const Body& b : scene.bodies) {
    if (!scene.materials[static_cast<std::size_t>(b.material)].explosive) continue;
    explosive.push_back(b.name);
    inside = inside || b.contains(d.point_m);
  }
  if (explosive.empty())
    r.fail("mode", "detonation mode '" + mode +
                       "' needs an explosive body (material with preset 'tnt'); use mode = "
                       "\"none\" or add a charge");
  if (!inside)
    r.fail("point", "detonation point " + fmtPoint(d.point_m, dims) +
                        " m lies outside every explosive body (" + join(explosive) + ")");
  if (!keptBySymmetry(scene, d.point_m))
    r.fail("point",
           "detonation point " + fmtPoint(d.point_m, dims) + discardedSide(scene, xy(d.point_m)));
  if (scene.numerics.geometry == GeometryKind::Axisymmetric && d.point_m.x() != 0.0)
    r.fail("point", "detonation point " + fmtPoint(d.point_m, dims) +
                        " m is off the axis: in an axisymmetric scene x is the radius and a point "
                        "at r > 0 is a ring; put the point on the axis (x = 0)");
}

void parseProbes(const Reader& top, Scene& scene) {
  const toml::node* n = top.node("probes");
  if (!n) return;
  auto a = n->as_array();
  if (a && a->empty()) return;  // probes = []
  if (!a || !a->is_array_of_tables())
    throw InputError(top.file(), lineOf(*n), "probes",
                     "expected an array of tables [[probes]], got " + typeName(*n));
  for (std::size_t i = 0; i < a->size(); ++i) {
    Reader r(top.file(), *a->get(i)->as_table(), "probes[" + std::to_string(i) + "]",
             {"name", "position", "quantity"});
    Probe p;
    p.case_line = r.line();
    p.name = r.string("name", "a string naming the probe");
    if (p.name.empty()) r.fail("name", "must not be empty");
    for (const Probe& q : scene.probes)
      if (q.name == p.name) r.fail("name", "a second probe named '" + p.name + "'");
    const int dims = pointDims(scene);
    p.position_m = r.point("position", Dimension::Length, dims);
    p.quantity = r.choice("quantity", {"pressure", "displacement"}, "pressure");
    if (!keptBySymmetry(scene, p.position_m))
      r.fail("position", "probe '" + p.name + "' at " + fmtPoint(p.position_m, dims) +
                             discardedSide(scene, xy(p.position_m)));
    if (p.quantity == "pressure") {
      bool inside = false;
      for (const Body& b : scene.bodies) inside = inside || b.contains(p.position_m);
      if (!inside)
        r.fail("position", "pressure probe '" + p.name + "' at " + fmtPoint(p.position_m, dims) +
                               " m lies outside all material");
    }
    scene.probes.push_back(std::move(p));
  }
}

// ---------------------------------------------------------------------------------------------
// [analysis]: damage metrics (src/analysis/damage.hpp). Defaults derived from the scene.

bool isShellCandidate(const Scene& scene, const Body& b) {
  const Shape::Kind k = b.add[0].kind;
  return (k == Shape::Kind::Annulus || k == Shape::Kind::Rectangle) &&
         scene.materials[static_cast<std::size_t>(b.material)].hasStrength();
}

// Within one dx of the shape of one of `shells` (a test point on a shell surface, paper Fig. 1).
bool nearShell(const Scene& scene, const std::vector<int>& shells, const Vec2& p) {
  const double dx = scene.numerics.dx_m;
  for (int s : shells) {
    const Body& b = scene.bodies[static_cast<std::size_t>(s)];
    if (b.add[0].contains(p)) return true;
    for (int k = 0; k < 8; ++k) {
      const double a = k * 0.25 * 3.14159265358979323846;
      if (b.add[0].contains(Vec2(p + dx * Vec2(std::cos(a), std::sin(a))))) return true;
    }
  }
  return false;
}

// A plate on the axis of an r–z scene: a rectangle of a material with strength from r = 0.
bool isPlateCandidate(const Scene& scene, const Body& b) {
  return scene.numerics.geometry == GeometryKind::Axisymmetric &&
         b.add[0].kind == Shape::Kind::Rectangle && b.add[0].min_m.x() <= 0.0 &&
         scene.materials[static_cast<std::size_t>(b.material)].hasStrength();
}

// Wider (in r) than thick (in z): a plate rather than a bar (the Taylor bar is a rectangle from
// the axis too).
bool isDefaultPlate(const Scene& scene, const Body& b) {
  const Shape& s = b.add[0];
  return isPlateCandidate(scene, b) && s.max_m.x() > s.max_m.y() - s.min_m.y();
}

// The body names of an [analysis] array (`key`), each checked by `accept` (its message when the
// body does not qualify, empty when it does), none twice.
std::vector<int> analysisBodies(const Reader& r, const toml::array& list, const std::string& key,
                                const Scene& scene,
                                const std::function<std::string(const Body&)>& accept) {
  std::vector<std::string> body_names;
  for (const Body& b : scene.bodies) body_names.push_back(b.name);
  std::vector<int> out;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const toml::node& e = *list.get(k);
    const std::string sk = "analysis." + key + "[" + std::to_string(k) + "]";
    auto s = e.as_string();
    if (!s) throw InputError(r.file(), lineOf(e), sk, "expected a body name, got " + typeName(e));
    const auto it = std::find(body_names.begin(), body_names.end(), s->get());
    if (it == body_names.end())
      throw InputError(r.file(), lineOf(e), sk,
                       "unknown body '" + s->get() + "'" + didYouMean(s->get(), body_names) +
                           " (bodies: " + join(body_names) + ")");
    const int idx = static_cast<int>(it - body_names.begin());
    if (const std::string why = accept(scene.bodies[static_cast<std::size_t>(idx)]); !why.empty())
      throw InputError(r.file(), lineOf(e), sk, "body '" + s->get() + "' " + why);
    if (std::find(out.begin(), out.end(), idx) != out.end())
      throw InputError(r.file(), lineOf(e), sk, "body '" + s->get() + "' listed twice");
    out.push_back(idx);
  }
  return out;
}

void parseAnalysis(const Reader& top, Scene& scene) {
  AnalysisSettings& a = scene.analysis;
  const toml::table* t = top.optTable("analysis");
  std::optional<Reader> r;
  if (t)
    r.emplace(top.file(), *t, "analysis",
              std::vector<std::string>{"shells", "plates", "points", "plastic_strain_threshold",
                                       "sigma_A", "sigma_B", "bond_distance"});
  auto contains = [](const std::vector<int>& v, int i) {
    return std::find(v.begin(), v.end(), i) != v.end();
  };
  // 3D: no damage metrics yet (README, 3D); an [analysis] table would promise them.
  if (scene.numerics.geometry == GeometryKind::ThreeD) {
    if (t)
      throw InputError(top.file(), lineOf(*t), "analysis",
                       "is for plane strain and axisymmetric scenes so far: a 3D scene measures "
                       "every pipe and box of a material with strength by itself (dish depth, "
                       "plastic and failed area, tear extent; README, 3D) and reads no settings "
                       "(leave [analysis] out; displacement probes give deflections at points)");
    return;
  }
  // Given shells first: a body listed there is no default plate.
  const toml::array* given_shells = r ? r->optArray("shells") : nullptr;
  if (given_shells)
    a.shell_bodies = analysisBodies(*r, *given_shells, "shells", scene, [&](const Body& b) {
      return isShellCandidate(scene, b) ? std::string()
                                        : "is not a shell: expected an annulus or rectangle of a "
                                          "material with strength";
    });
  // `shells = []`: no shell metrics (a Taylor bar is a rectangle of steel, not a hull).
  if (const toml::array* pl = r ? r->optArray("plates") : nullptr) {
    if (scene.numerics.geometry != GeometryKind::Axisymmetric && !pl->empty())
      r->fail("plates",
              "plate metrics (hole radius, deflection on the axis) are for a plate on the axis "
              "of an axisymmetric scene (numerics.geometry = \"axisymmetric\"); in plane strain "
              "list the plate in analysis.shells");
    a.plate_bodies = analysisBodies(*r, *pl, "plates", scene, [&](const Body& b) {
      const int idx = static_cast<int>(&b - scene.bodies.data());
      if (!isPlateCandidate(scene, b))
        return std::string(
            "is not a plate on the axis: expected a rectangle from r = 0 (min = [0, z0]) of a "
            "material with strength");
      if (contains(a.shell_bodies, idx))
        return std::string("is listed in analysis.shells too; a body is a shell or a plate");
      return std::string();
    });
  } else {
    for (std::size_t i = 0; i < scene.bodies.size(); ++i)
      if (isDefaultPlate(scene, scene.bodies[i]) && !contains(a.shell_bodies, static_cast<int>(i)))
        a.plate_bodies.push_back(static_cast<int>(i));
  }
  if (!given_shells)
    for (std::size_t i = 0; i < scene.bodies.size(); ++i)
      if (isShellCandidate(scene, scene.bodies[i]) &&
          !contains(a.plate_bodies, static_cast<int>(i)))
        a.shell_bodies.push_back(static_cast<int>(i));
  const toml::node* pn = r ? r->node("points") : nullptr;
  if (pn) {
    auto arr = pn->as_array();
    if (!arr || (!arr->empty() && !arr->is_array_of_tables()))
      r->fail("points", "expected an array of inline tables [{name = \"A\", position = [x, y]}]");
    for (std::size_t k = 0; k < arr->size(); ++k) {
      Reader pr(top.file(), *arr->get(k)->as_table(), "analysis.points[" + std::to_string(k) + "]",
                {"name", "position"});
      AnalysisSettings::Point p;
      p.name = pr.string("name", "a string naming the point");
      if (p.name.empty()) pr.fail("name", "must not be empty");
      for (const auto& q : a.deflection_points)
        if (q.name == p.name) pr.fail("name", "a second point named '" + p.name + "'");
      p.position_m = pr.vec2("position", Dimension::Length);
      if (!nearShell(scene, a.shell_bodies, p.position_m))
        pr.fail("position", "point '" + p.name + "' at " + fmtPoint(p.position_m) +
                                " m is not within one dx of a shell body");
      a.deflection_points.push_back(p);
    }
  } else {
    // Default: the displacement probes that lie on a shell (points A, B of paper Fig. 1).
    for (const Probe& p : scene.probes)
      if (p.quantity == "displacement" && nearShell(scene, a.shell_bodies, xy(p.position_m)))
        a.deflection_points.push_back({p.name, xy(p.position_m)});
  }
  if (!r) return;
  if (auto v = r->optPositive("plastic_strain_threshold", Dimension::Dimensionless)) {
    if (*v >= 1.0) r->fail("plastic_strain_threshold", "expected a strain in (0, 1)");
    a.plastic_strain_threshold = *v;
  }
  if (auto v = r->optPositive("sigma_A", Dimension::Pressure)) a.sigma_a_pa = *v;
  if (auto v = r->optPositive("sigma_B", Dimension::Pressure)) a.sigma_b_pa = *v;
  if (!(a.sigma_b_pa > a.sigma_a_pa))
    r->fail(r->has("sigma_B") ? "sigma_B" : "sigma_A",
            "the ultimate strength sigma_B must exceed the elastic limit sigma_A");
  if (auto v = r->optPositive("bond_distance", Dimension::Dimensionless)) {
    if (*v < 1.0 || *v > 3.0) r->fail("bond_distance", "expected a number of dx within [1, 3]");
    a.bond_distance_dx = *v;
  }
}

RenderRegion parseRegion(const Reader& parent, std::string_view key) {
  const toml::table* t = parent.optTable(key);
  Reader r(parent.file(), *t, parent.keyPath(key), {"center", "radius", "min", "max"});
  RenderRegion g;
  const bool circle = r.has("center") || r.has("radius");
  const bool rect = r.has("min") || r.has("max");
  if (circle == rect)
    throw InputError(parent.file(), parent.lineOf(key), parent.keyPath(key),
                     "expected {center = [x, y], radius = r} or {min = [x, y], max = [x, y]}");
  if (circle) {
    g.kind = RenderRegion::Kind::Circle;
    g.center_m = r.vec2("center", Dimension::Length);
    g.radius_m = r.positive("radius", Dimension::Length);
  } else {
    g.kind = RenderRegion::Kind::Rectangle;
    g.min_m = r.vec2("min", Dimension::Length);
    g.max_m = r.vec2("max", Dimension::Length);
    if (!(g.max_m.x() > g.min_m.x() && g.max_m.y() > g.min_m.y()))
      r.fail("max", "must exceed min in both x and y");
  }
  return g;
}

void parseRange(const Reader& r, std::string_view key, Dimension dim, double out[2]) {
  const toml::node* n = r.node(key);
  if (!n) return;
  const Vec2 v = r.vec2Of(*n, dim, r.keyPath(key));
  if (!(v.y() > v.x())) r.fail(key, "expected [low, high] with high > low");
  out[0] = v.x();
  out[1] = v.y();
}

// The frames' two coordinates of a 3D point (Outputs::CutPlane): the plane's in-plane axes.
Vec2 inCutPlane(const Outputs::CutPlane& cut, const Vec3& p) {
  return cut.axis == 2   ? Vec2(p.x(), p.y())
         : cut.axis == 1 ? Vec2(p.x(), p.z())
                         : Vec2(p.y(), p.z());
}

// Default frame regions: 10 charge radii about the detonation point (or the origin), in the
// frames' coordinates.
void defaultRegions(const Scene& scene, Outputs& o) {
  const Vec3 d =
      scene.detonation.mode != Detonation::Mode::None ? scene.detonation.point_m : Vec3::Zero();
  const Vec2 c = scene.numerics.geometry == GeometryKind::ThreeD ? inCutPlane(o.cut, d) : xy(d);
  const double reach = 10.0 * scene.charge_radius_m;
  o.pressure_region.kind = RenderRegion::Kind::Circle;
  o.pressure_region.center_m = c;
  o.pressure_region.radius_m = reach;
  o.strain_region.kind = RenderRegion::Kind::Rectangle;
  o.strain_region.min_m = c - Vec2::Constant(reach);
  o.strain_region.max_m = c + Vec2::Constant(reach);
}

void parseOutput(const Reader& top, Scene& scene, const CaseInfo& info) {
  Outputs& o = scene.outputs;
  const double end = info.end_time_s;
  defaultRegions(scene, o);
  o.interval_s = std::min(1e-5, end);
  const toml::table* t = top.optTable("output");
  if (!t) return;
  Reader r(top.file(), *t, "output",
           {"interval", "probe_interval", "vtp", "vtp_compression", "frames", "mirror",
            "revolve_sectors", "cut", "pressure_region", "pressure_range", "strain_region",
            "strain_range", "image_size", "montage_times"});
  if (auto v = r.optPositive("interval", Dimension::Time)) {
    o.interval_s = *v;
    if (o.interval_s > end)
      r.fail("interval", "output interval " + fmtNum(o.interval_s) + " s is longer than end_time " +
                             fmtNum(end) + " s");
    if (end / o.interval_s > kMaxFrames)
      r.fail("interval",
             "end_time / interval = " + std::to_string(std::llround(end / o.interval_s)) +
                 " outputs, more than 100000; lengthen the interval");
  }
  if (auto v = r.optPositive("probe_interval", Dimension::Time)) {
    o.probe_interval_s = *v;
    if (o.probe_interval_s > end)
      r.fail("probe_interval", "probe interval " + fmtNum(o.probe_interval_s) +
                                   " s is longer than end_time " + fmtNum(end) +
                                   " s; leave it out to sample the probes after every step");
  }
  o.vtp = r.boolean("vtp", o.vtp);
  o.vtp_compression = r.choice("vtp_compression", {"zlib", "lz4"}, "zlib") == "lz4"
                          ? Outputs::Compression::LZ4
                          : Outputs::Compression::ZLib;
  o.frames = r.boolean("frames", o.frames);
  o.mirror_full_model = r.boolean("mirror", o.mirror_full_model);
  o.revolve_sectors = static_cast<int>(r.integer("revolve_sectors", 0, 0, 360));
  if (o.revolve_sectors > 0 && scene.numerics.geometry != GeometryKind::Axisymmetric)
    r.fail("revolve_sectors",
           "a revolved series needs an axisymmetric scene (numerics.geometry = "
           "\"axisymmetric\"); this scene is plane strain, so there is no axis to revolve about "
           "(leave revolve_sectors out or set it to 0)");
  if (o.revolve_sectors > 0 && !o.vtp)
    r.fail("revolve_sectors", "a revolved series is a .vtp series, but output.vtp = false");
  if (r.has("cut")) {
    if (scene.numerics.geometry != GeometryKind::ThreeD)
      r.fail("cut",
             "a cut plane is for 3D scenes (numerics.geometry = \"3d\"); the plane "
             "scenes' frames show the whole model plane");
    const SymmetryPlane pl = parseSymmetry(r, *r.node("cut"), r.keyPath("cut"), 3);
    o.cut = {pl.axis, pl.offset_m};
    defaultRegions(scene, o);
  }
  if (r.has("pressure_region")) o.pressure_region = parseRegion(r, "pressure_region");
  if (r.has("strain_region")) o.strain_region = parseRegion(r, "strain_region");
  parseRange(r, "pressure_range", Dimension::Pressure, o.pressure_range_pa);
  parseRange(r, "strain_range", Dimension::Dimensionless, o.strain_range);
  o.image_px = static_cast<int>(r.integer("image_size", o.image_px, 16, 16384));
  if (const toml::array* a = r.optArray("montage_times")) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string k = r.keyPath("montage_times") + "[" + std::to_string(i) + "]";
      const double tm = r.quantityOf(*a->get(i), Dimension::Time, k);
      if (!(tm >= 0.0 && tm <= end))
        throw InputError(top.file(), lineOf(*a->get(i)), k,
                         "montage time must lie within [0, end_time = " + fmtNum(end) + " s]");
      o.montage_times_s.push_back(tm);
    }
  }
}

// A time interval, or "off" (returned as 0).
double intervalOrOff(const Reader& r, std::string_view key, double def) {
  const toml::node* n = r.node(key);
  if (!n) return def;
  if (auto s = n->as_string(); s && s->get() == "off") return 0.0;
  const double v = r.quantityOf(*n, Dimension::Time, r.keyPath(key));
  r.require(key, v > 0.0, "positive (or \"off\")", v);
  return v;
}

void parseCheckpoint(const Reader& top, Scene& scene, const CaseInfo& info) {
  const toml::table* t = top.optTable("checkpoint");
  if (!t) return;
  Reader r(top.file(), *t, "checkpoint", {"every_wall", "every_sim"});
  CheckpointSettings& c = scene.checkpoint;
  c.every_wall_s = intervalOrOff(r, "every_wall", c.every_wall_s);
  if (c.every_wall_s > 0.0 && c.every_wall_s < 1.0)
    r.fail("every_wall", "a checkpoint every " + fmtNum(c.every_wall_s) +
                             " s of wall time would spend the run writing checkpoints; use at "
                             "least \"1 s\" (or \"off\")");
  c.every_sim_s = intervalOrOff(r, "every_sim", c.every_sim_s);
  if (c.every_sim_s > info.end_time_s)
    r.fail("every_sim", "checkpoint interval " + fmtNum(c.every_sim_s) +
                            " s is longer than end_time " + fmtNum(info.end_time_s) +
                            " s, so no checkpoint would be written; shorten it or use \"off\"");
  if (c.every_sim_s > 0.0 && info.end_time_s / c.every_sim_s > kMaxFrames)
    r.fail("every_sim", "end_time / every_sim = " +
                            std::to_string(std::llround(info.end_time_s / c.every_sim_s)) +
                            " checkpoints, more than 100000; lengthen the interval");
}

// Every body inside a given domain box (its bounding box, clipped to the kept side of the
// symmetry planes).
void checkBodiesInDomain(const Scene& scene) {
  const Domain& d = scene.domain;
  if (!d.given) return;
  for (std::size_t i = 0; i < scene.bodies.size(); ++i) {
    const Body& b = scene.bodies[i];
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (const Shape& s : b.add) {
      Vec3 slo, shi;
      s.bounds(slo, shi);
      lo = lo.cwiseMin(slo), hi = hi.cwiseMax(shi);
    }
    if (b.fill_below_y_m) hi.y() = std::min(hi.y(), *b.fill_below_y_m);
    for (const SymmetryPlane& pl : scene.numerics.symmetry) pl.clip(lo[pl.axis], hi[pl.axis]);
    const int dims = pointDims(scene);
    if ((lo.head(dims).array() < d.min_m.head(dims).array()).any() ||
        (hi.head(dims).array() > d.max_m.head(dims).array()).any())
      throw InputError(scene.source_file, b.case_line, "bodies[" + std::to_string(i) + "]",
                       "body '" + b.name + "' (bounds " + fmtPoint(lo, dims) + " to " +
                           fmtPoint(hi, dims) + " m) extends outside numerics.domain " +
                           fmtPoint(d.min_m, dims) + " to " + fmtPoint(d.max_m, dims) +
                           " m (line " + std::to_string(d.case_line) + ")");
  }
}

std::string stem(const std::string& path) {
  std::string s = path.substr(path.find_last_of('/') + 1);
  const std::size_t dot = s.rfind('.');
  if (dot != std::string::npos && dot > 0) s.erase(dot);
  return s.empty() ? "case" : s;
}

}  // namespace

std::string closestMatch(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const std::string& c : candidates) {
    // Case-insensitive Levenshtein distance.
    const std::size_t n = word.size(), m = c.size();
    if (n > 64 || m > 64) continue;
    std::vector<std::size_t> prev(m + 1), cur(m + 1);
    for (std::size_t j = 0; j <= m; ++j) prev[j] = j;
    for (std::size_t i = 1; i <= n; ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= m; ++j) {
        const bool same = std::tolower(static_cast<unsigned char>(word[i - 1])) ==
                          std::tolower(static_cast<unsigned char>(c[j - 1]));
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
      }
      std::swap(prev, cur);
    }
    if (prev[m] < best_d) {
      best_d = prev[m];
      best = c;
    }
  }
  if (best.empty() || best_d > 2 || 2 * best_d >= std::max<std::size_t>(word.size(), 2)) return "";
  return best;
}

Scene parseCase(const std::string& text, const std::string& source_name) {
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(source_name, static_cast<int>(e.source().begin.line), "",
                     "TOML syntax error: " + std::string(e.description()));
  }
  Scene scene;
  scene.source_file = source_name;
  scene.source_text = text;
  scene.name = stem(source_name);
  const Reader top(source_name, root, "",
                   {"case", "numerics", "materials", "bodies", "detonation", "probes", "output",
                    "checkpoint", "analysis"});
  const CaseInfo info = parseCaseTable(top, scene);
  const SolidGradientChoice solid = parseNumerics(top, scene);
  scene.numerics.end_time_s = info.end_time_s;
  parseMaterials(top, scene);
  settleSolidGradient(top.file(), solid, scene);
  parseBodies(top, scene);
  // Charge radius for the normalised damage metrics: given, or the first explosive disk's.
  scene.charge_radius_m = 0.1;
  if (info.charge_radius_m) {
    scene.charge_radius_m = *info.charge_radius_m;
  } else {
    for (const Body& b : scene.bodies)
      if (scene.materials[static_cast<std::size_t>(b.material)].explosive &&
          (b.add[0].kind == Shape::Kind::Disk || b.add[0].kind == Shape::Kind::Sphere)) {
        scene.charge_radius_m = b.add[0].radius_m;
        break;
      }
  }
  parseDetonation(top, scene);
  parseProbes(top, scene);
  parseOutput(top, scene, info);
  parseCheckpoint(top, scene, info);
  checkBodiesInDomain(scene);
  checkBodyResolution(scene);
  parseAnalysis(top, scene);
  return scene;
}

Scene loadCase(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(path, 0, "", std::string("cannot open case file: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "", "cannot read case file");
  return parseCase(ss.str(), path);
}

}  // namespace undex
