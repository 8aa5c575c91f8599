// Case files: units, every bad input named by file, line and key, a bounded mutation fuzz test,
// and every file in cases/ parsing.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "case/case_file.hpp"
#include "case/default_case.hpp"
#include "case/units.hpp"
#include "core/error.hpp"
#include "geometry/fill_level.hpp"
#include "geometry/lattice.hpp"
#include "geometry/lattice3d.hpp"

#ifndef UNDEX_SOURCE_DIR
#error "define UNDEX_SOURCE_DIR (the repository root) for the test"
#endif

namespace undex {
namespace {

namespace fs = std::filesystem;
using units::Dimension;

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
std::string repo(const std::string& rel) {
  return std::string(UNDEX_SOURCE_DIR) + "/" + rel;
}

// ---------------------------------------------------------------------------------------------
// Units

TEST(Units, ParsesSiAndPrefixedUnits) {
  struct Row {
    const char* text;
    Dimension dim;
    double si;
  } rows[] = {
      {"5 mm", Dimension::Length, 0.005},
      {"5mm", Dimension::Length, 0.005},
      {"-3.9 m", Dimension::Length, -3.9},
      {"+2 cm", Dimension::Length, 0.02},
      {"1.6 ms", Dimension::Time, 1.6e-3},
      {"480 us", Dimension::Time, 480e-6},
      {"480 \xC2\xB5s", Dimension::Time, 480e-6},  // µ (micro sign)
      {"480 \xCE\xBCs", Dimension::Time, 480e-6},  // μ (Greek mu)
      {"2 min", Dimension::Time, 120.0},
      {"2 GPa", Dimension::Pressure, 2e9},
      {"1 bar", Dimension::Pressure, 1e5},
      {"1 atm", Dimension::Pressure, 101325.0},
      {"7 GJ/m^3", Dimension::Pressure, 7e9},
      {"7830 kg/m^3", Dimension::Density, 7830.0},
      {"7830 kg/m\xC2\xB3", Dimension::Density, 7830.0},
      {"7.83 g/cm^3", Dimension::Density, 7830.0},
      {"1647 m/s", Dimension::Velocity, 1647.0},
      {"6.93 km/s", Dimension::Velocity, 6930.0},
      {"6.93 mm/us", Dimension::Velocity, 6930.0},
      {"1647 m*s^-1", Dimension::Velocity, 1647.0},
      {"4.294 MJ/kg", Dimension::SpecificEnergy, 4.294e6},
      {"477 J/(kg K)", Dimension::SpecificHeat, 477.0},
      {"477 J/kg/K", Dimension::SpecificHeat, 477.0},
      {"1793 K", Dimension::Temperature, 1793.0},
      {"1 1/s", Dimension::Rate, 1.0},
      {"1e3 /s", Dimension::Rate, 1000.0},
      {"0.3", Dimension::Dimensionless, 0.3},
      {"1e-3 s", Dimension::Time, 1e-3},
  };
  for (const Row& r : rows) {
    SCOPED_TRACE(r.text);
    EXPECT_NEAR(units::parseQuantity(r.text, r.dim, "f.toml", 3, "k"), r.si,
                1e-12 * std::abs(r.si));
  }
}

TEST(Units, ErrorsNameFileLineKeyFoundAndExpected) {
  struct Row {
    const char* text;
    Dimension dim;
    const char* fragment;
  } rows[] = {
      {"5 kg", Dimension::Length, "unit 'kg' is a mass; expected a length (m, mm"},
      {"5 furlong", Dimension::Length, "unknown unit 'furlong' in '5 furlong'; expected a length"},
      {"5 ms", Dimension::Length, "unit 'ms' is a time; expected a length"},
      {"1.6", Dimension::Time, "has no unit"},
      {"fast", Dimension::Velocity, "is not a number with a unit"},
      {"1e400 m", Dimension::Length, "not a number"},
      {"inf m", Dimension::Length, "not a number"},
      {"2 GPa", Dimension::Density, "is a pressure; expected a density (kg/m^3"},
      {"5 m^9", Dimension::Length, "unknown unit"},
      {"5 m//s", Dimension::Velocity, "unknown unit"},
      {"5 (m", Dimension::Length, "unknown unit"},
      {"3 m", Dimension::Dimensionless, "expected a plain number"},
  };
  for (const Row& r : rows) {
    SCOPED_TRACE(r.text);
    try {
      units::parseQuantity(r.text, r.dim, "f.toml", 7, "numerics.dx");
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "f.toml");
      EXPECT_EQ(e.line(), 7);
      EXPECT_EQ(e.key(), "numerics.dx");
      EXPECT_NE(std::string(e.what()).find(r.fragment), std::string::npos) << e.what();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// A small valid case; the bad cases below change one line of it (line numbers as marked).

const std::string kBase =
    "[case]\n"                          // 1
    "end_time = \"100 us\"\n"           // 2
    "[numerics]\n"                      // 3
    "dx = \"5 mm\"\n"                   // 4
    "symmetry = [\"x=0\"]\n"            // 5
    "[materials.tnt]\n"                 // 6
    "preset = \"tnt\"\n"                // 7
    "[materials.water]\n"               // 8
    "preset = \"water\"\n"              // 9
    "[[bodies]]\n"                      // 10
    "name = \"charge\"\n"               // 11
    "material = \"tnt\"\n"              // 12
    "shape = \"disk\"\n"                // 13
    "radius = \"0.05 m\"\n"             // 14
    "[[bodies]]\n"                      // 15
    "name = \"water\"\n"                // 16
    "material = \"water\"\n"            // 17
    "shape = \"disk\"\n"                // 18
    "radius = \"0.5 m\"\n"              // 19
    "subtract_bodies = [\"charge\"]\n"  // 20
    "[detonation]\n"                    // 21
    "point = [0, 0]\n"                  // 22
    "[[probes]]\n"                      // 23
    "name = \"p\"\n"                    // 24
    "position = [-0.2, 0]\n"            // 25
    "[output]\n"                        // 26
    "interval = \"10 us\"\n";           // 27

// kBase with the (unique) line `from` replaced by `to` (which may hold several lines).
std::string edit(const std::string& from, const std::string& to) {
  const std::string needle = from + "\n";
  const std::size_t at = kBase.find(needle);
  if (at == std::string::npos || kBase.find(needle, at + 1) != std::string::npos)
    throw std::logic_error("edit(): '" + from + "' is not a unique line of kBase");
  std::string s = kBase;
  s.replace(at, needle.size(), to + "\n");
  return s;
}

TEST(CaseFile, BaseCaseIsValid) {
  const Scene sc = parseCase(kBase, "base.toml");
  EXPECT_EQ(sc.name, "base");
  EXPECT_EQ(sc.source_file, "base.toml");
  ASSERT_EQ(sc.bodies.size(), 2u);
  EXPECT_EQ(sc.bodies[0].case_line, 10);
  EXPECT_EQ(sc.bodies[1].case_line, 15);
  ASSERT_EQ(sc.probes.size(), 1u);
  EXPECT_EQ(sc.probes[0].case_line, 23);
  EXPECT_EQ(sc.bodies[1].subtract.size(), 1u);
  EXPECT_EQ(sc.detonation.mode, Detonation::Mode::Programmed);
  EXPECT_DOUBLE_EQ(sc.numerics.end_time_s, 100e-6);
  EXPECT_DOUBLE_EQ(sc.charge_radius_m, 0.05);  // from the explosive disk
  EXPECT_DOUBLE_EQ(sc.outputs.interval_s, 10e-6);
  EXPECT_NO_THROW(buildParticles(sc));
}

struct BadCase {
  const char* what;
  std::string text;
  int line;
  const char* key;
  const char* fragment;
};

std::vector<BadCase> badCases() {
  return {
      {"syntax error", edit("dx = \"5 mm\"", "dx = \"5 mm"), 4, "", "TOML syntax error"},
      {"duplicate key", edit("dx = \"5 mm\"", "dx = \"5 mm\"\ndx = \"4 mm\""), 5, "",
       "TOML syntax error"},
      {"unknown top-level table", kBase + "[outptu]\nvtp = true\n", 28, "outptu",
       "did you mean 'output'?"},
      {"unknown top-level key", edit("[case]", "materails = 1\n[case]"), 1, "materails",
       "did you mean 'materials'?"},
      {"unknown key in numerics", edit("dx = \"5 mm\"", "dx = \"5 mm\"\nkernal = \"wendland_c2\""),
       5, "numerics.kernal", "did you mean 'kernel'?"},
      {"bad pair precision", edit("dx = \"5 mm\"", "dx = \"5 mm\"\npair_precision = \"half\""), 5,
       "numerics.pair_precision", "float32"},
      {"unknown key in body", edit("radius = \"0.5 m\"", "raduis = \"0.5 m\""), 19,
       "bodies[1].raduis", "did you mean 'radius'?"},
      {"unknown key in material", edit("preset = \"water\"", "preset = \"water\"\nc00 = 1500"), 10,
       "materials.water.c00", "did you mean 'c0'?"},
      {"detonation speed on water", edit("preset = \"water\"", "preset = \"water\"\nD = 6930"), 10,
       "materials.water.D", "applies to explosives only"},
      {"missing end_time", edit("end_time = \"100 us\"", "name = \"x\""), 1, "case.end_time",
       "missing required key"},
      {"missing dx", edit("dx = \"5 mm\"", "cfl = 0.3"), 3, "numerics.dx", "missing required key"},
      {"missing body material", edit("material = \"water\"", "lattice = \"square\""), 15,
       "bodies[1].material", "missing required key"},
      {"missing case table", edit("[case]\nend_time = \"100 us\"", ""), 0, "case",
       "missing required table [case]"},
      {"dx wrong type", edit("dx = \"5 mm\"", "dx = true"), 4, "numerics.dx", "got a boolean"},
      {"dx wrong dimension", edit("dx = \"5 mm\"", "dx = \"5 kg\""), 4, "numerics.dx",
       "unit 'kg' is a mass; expected a length"},
      {"dx unknown unit", edit("dx = \"5 mm\"", "dx = \"5 furlong\""), 4, "numerics.dx",
       "unknown unit 'furlong'"},
      {"dx negative", edit("dx = \"5 mm\"", "dx = -0.005"), 4, "numerics.dx", "must be positive"},
      {"dx zero", edit("dx = \"5 mm\"", "dx = \"0 mm\""), 4, "numerics.dx", "must be positive"},
      {"end_time negative", edit("end_time = \"100 us\"", "end_time = \"-1 ms\""), 2,
       "case.end_time", "must be positive"},
      {"end_time wrong unit", edit("end_time = \"100 us\"", "end_time = \"100 m\""), 2,
       "case.end_time", "expected a time"},
      {"interval > end_time", edit("interval = \"10 us\"", "interval = \"1 ms\""), 27,
       "output.interval", "longer than end_time"},
      {"too many frames", edit("interval = \"10 us\"", "interval = \"0.0001 us\""), 27,
       "output.interval", "more than 100000"},
      {"interval zero", edit("interval = \"10 us\"", "interval = 0"), 27, "output.interval",
       "must be positive"},
      {"cfl above 1", edit("dx = \"5 mm\"", "dx = \"5 mm\"\ncfl = 1.5"), 5, "numerics.cfl",
       "within (0, 1]"},
      {"cfl zero", edit("dx = \"5 mm\"", "dx = \"5 mm\"\ncfl = 0"), 5, "numerics.cfl",
       "within (0, 1]"},
      {"h_over_dx too small", edit("dx = \"5 mm\"", "dx = \"5 mm\"\nh_over_dx = 0.5"), 5,
       "numerics.h_over_dx", "within [1, 3]"},
      {"kernel unknown", edit("dx = \"5 mm\"", "dx = \"5 mm\"\nkernel = \"gauss\""), 5,
       "numerics.kernel", "unknown value 'gauss'"},
      {"symmetry axis", edit("symmetry = [\"x=0\"]", "symmetry = [\"z=0\"]"), 5,
       "numerics.symmetry[0]", "a plane normal to z ('z=0') needs a 3D scene"},
      {"symmetry value", edit("symmetry = [\"x=0\"]", "symmetry = [\"x=abc\"]"), 5,
       "numerics.symmetry[0]", "cannot parse plane 'x=abc'"},
      {"symmetry twice", edit("symmetry = [\"x=0\"]", "symmetry = [\"x=0\", \"x=1\"]"), 5,
       "numerics.symmetry[1]", "a second symmetry plane"},
      {"unknown preset", edit("preset = \"tnt\"", "preset = \"tnx\""), 7, "materials.tnt.preset",
       "unknown material preset 'tnx'; did you mean 'tnt'?"},
      {"material key not for EOS", edit("preset = \"water\"", "preset = \"water\"\nomega = 0.3"),
       10, "materials.water.omega", "does not apply to the Mie-Grüneisen EOS"},
      {"rho0 negative", edit("preset = \"water\"", "preset = \"water\"\nrho0 = -1000"), 10,
       "materials.water.rho0", "must be positive"},
      {"rho0 wrong unit", edit("preset = \"water\"", "preset = \"water\"\nrho0 = \"1000 kg/m^2\""),
       10, "materials.water.rho0", "expected a density"},
      {"failure without plasticity",
       edit("preset = \"water\"", "preset = \"water\"\nfailure = \"plastic_strain\""), 10,
       "materials.water.failure", "failure needs plastic strain"},
      {"strength without shear modulus",
       edit("preset = \"water\"", "preset = \"water\"\nstrength = \"elastic\""), 10,
       "materials.water.shear_modulus", "positive shear_modulus"},
      {"body unknown material", edit("material = \"water\"", "material = \"watr\""), 17,
       "bodies[1].material", "unknown material 'watr'; did you mean 'water'?"},
      {"unknown subtract body",
       edit("subtract_bodies = [\"charge\"]", "subtract_bodies = [\"charg\"]"), 20,
       "bodies[1].subtract_bodies[0]", "unknown body 'charg'; did you mean 'charge'?"},
      {"shape unknown",
       edit("shape = \"disk\"\nradius = \"0.5 m\"", "shape = \"circle\"\nradius = 1"), 18,
       "bodies[1].shape", "unknown value 'circle'"},
      {"key not for shape",
       edit("radius = \"0.5 m\"", "radius = \"0.5 m\"\ninner_radius = \"0.1 m\""), 20,
       "bodies[1].inner_radius", "does not apply to shape 'disk'"},
      {"inner >= outer",
       edit("shape = \"disk\"\nradius = \"0.5 m\"",
            "shape = \"annulus\"\nouter_radius = \"0.5 m\"\ninner_radius = \"0.6 m\""),
       20, "bodies[1].inner_radius", "must be smaller than outer_radius"},
      {"radius negative", edit("radius = \"0.5 m\"", "radius = \"-0.5 m\""), 19, "bodies[1].radius",
       "must be positive"},
      {"center not a pair", edit("radius = \"0.5 m\"", "radius = \"0.5 m\"\ncenter = [0, 0, 0]"),
       20, "bodies[1].center", "expected a pair [x, y]"},
      {"duplicate body name", edit("name = \"water\"", "name = \"charge\""), 16, "bodies[1].name",
       "must be unique"},
      {"bad subtract entry",
       edit("subtract_bodies = [\"charge\"]", "subtract = [{shape = \"disk\", radius = \"5 kg\"}]"),
       20, "bodies[1].subtract[0].radius", "is a mass"},
      {"thin body", edit("radius = \"0.05 m\"", "radius = \"5 mm\""), 10, "bodies[0]",
       "only 2.00 particles across"},
      {"detonation outside charge", edit("point = [0, 0]", "point = [-0.3, 0]"), 22,
       "detonation.point", "outside every explosive body (charge)"},
      {"detonation mode unknown", edit("point = [0, 0]", "mode = \"delayed\"\npoint = [0, 0]"), 22,
       "detonation.mode", "unknown value 'delayed'"},
      {"detonation without explosive", edit("material = \"tnt\"", "material = \"water\""), 21,
       "detonation.mode", "needs an explosive body"},
      {"probe outside material", edit("position = [-0.2, 0]", "position = [-0.9, 0]"), 25,
       "probes[0].position", "lies outside all material"},
      {"probe on discarded side", edit("position = [-0.2, 0]", "position = [0.2, 0]"), 25,
       "probes[0].position", "discarded side"},
      {"probe position wrong type", edit("position = [-0.2, 0]", "position = \"-0.2, 0\""), 25,
       "probes[0].position", "expected a pair [x, y]"},
      {"probe quantity", edit("position = [-0.2, 0]", "position = [-0.2, 0]\nquantity = \"temp\""),
       26, "probes[0].quantity", "unknown value 'temp'"},
      {"montage time beyond end",
       edit("interval = \"10 us\"", "interval = \"10 us\"\nmontage_times = [\"1 ms\"]"), 28,
       "output.montage_times[0]", "within [0, end_time"},
      {"image size not integer",
       edit("interval = \"10 us\"", "interval = \"10 us\"\nimage_size = \"big\""), 28,
       "output.image_size", "expected an integer"},
      {"region neither circle nor box",
       edit("interval = \"10 us\"",
            "interval = \"10 us\"\npressure_region = {radius = 1, min = [0, 0]}"),
       28, "output.pressure_region", "expected {center"},
      {"pressure range reversed",
       edit("interval = \"10 us\"",
            "interval = \"10 us\"\npressure_range = [\"2 GPa\", \"0 GPa\"]"),
       28, "output.pressure_range", "high > low"},
      {"probes not a table array",
       "probes = 3\n" + edit("[[probes]]\nname = \"p\"\nposition = [-0.2, 0]", ""), 1, "probes",
       "expected an array of tables"},
      {"checkpoint every_sim beyond end", kBase + "[checkpoint]\nevery_sim = \"1 ms\"\n", 29,
       "checkpoint.every_sim", "longer than end_time"},
      {"checkpoint every_wall too short", kBase + "[checkpoint]\nevery_wall = \"10 ms\"\n", 29,
       "checkpoint.every_wall", "use at least \"1 s\""},
      {"checkpoint every_wall wrong unit", kBase + "[checkpoint]\nevery_wall = \"10 m\"\n", 29,
       "checkpoint.every_wall", "expected a time"},
      {"checkpoint every_sim negative", kBase + "[checkpoint]\nevery_sim = \"-5 us\"\n", 29,
       "checkpoint.every_sim", "must be positive (or \"off\")"},
      {"checkpoint unknown key", kBase + "[checkpoint]\nevery = \"5 us\"\n", 29, "checkpoint.every",
       "unknown key"},
      {"body outside the domain",
       edit("dx = \"5 mm\"", "dx = \"5 mm\"\ndomain = {min = [-0.4, -0.4], max = [0, 0.4]}"), 16,
       "bodies[1]", "extends outside numerics.domain"},
      {"domain reversed",
       edit("dx = \"5 mm\"", "dx = \"5 mm\"\ndomain = {min = [0, 0], max = [-1, 1]}"), 5,
       "numerics.domain.max", "must exceed min"},
      {"domain and margin",
       edit("dx = \"5 mm\"",
            "dx = \"5 mm\"\ndomain = {min = [-1, -1], max = [0, 1]}\ndomain_margin = 0.1"),
       6, "numerics.domain_margin", "not both"},
      {"domain margin negative", edit("dx = \"5 mm\"", "dx = \"5 mm\"\ndomain_margin = -0.1"), 5,
       "numerics.domain_margin", "non-negative"},
      {"end_time wrong type", edit("end_time = \"100 us\"", "end_time = [1]"), 2, "case.end_time",
       "got an array"},
      {"unknown solid gradient", edit("dx = \"5 mm\"", "dx = \"5 mm\"\nsolid_gradient = \"cubic\""),
       5, "numerics.solid_gradient", "unknown value 'cubic'"},
      {"solid kernel without a conjugate solid gradient",
       edit("dx = \"5 mm\"", "dx = \"5 mm\"\nsolid_kernel = \"wendland_c2\""), 5,
       "numerics.solid_kernel", "needs solid_gradient = \"quadratic\" or \"linear\""},
      {"solid kernel with the kernel form",
       edit("dx = \"5 mm\"",
            "dx = \"5 mm\"\nsolid_gradient = \"kernel\"\nsolid_kernel = \"wendland_c2\""),
       6, "numerics.solid_kernel", "needs solid_gradient = \"quadratic\" or \"linear\""},
      {"unknown solid kernel",
       edit("dx = \"5 mm\"",
            "dx = \"5 mm\"\nsolid_gradient = \"quadratic\"\nsolid_kernel = \"wendland\""),
       6, "numerics.solid_kernel", "unknown value 'wendland'"},
      {"solid dt bound without a conjugate solid gradient",
       edit("dx = \"5 mm\"", "dx = \"5 mm\"\nsolid_dt_bound = \"two_hop\""), 5,
       "numerics.solid_dt_bound", "needs solid_gradient = \"quadratic\" or \"linear\""},
      {"unknown solid dt bound",
       edit("dx = \"5 mm\"",
            "dx = \"5 mm\"\nsolid_gradient = \"quadratic\"\nsolid_dt_bound = \"twohop\""),
       6, "numerics.solid_dt_bound", "unknown value 'twohop'"},
      {"solid gradient in r-z",
       edit("symmetry = [\"x=0\"]", "geometry = \"axisymmetric\"\nsolid_gradient = \"linear\""), 6,
       "numerics.solid_gradient", "is for plane strain and 3D so far"},
      // Axisymmetric (r–z) scenes: x is the radius.
      {"r-z axial force in plane strain",
       edit("dx = \"5 mm\"", "dx = \"5 mm\"\nrz_axial_force = \"area\""), 5,
       "numerics.rz_axial_force", "is for geometry = \"axisymmetric\" only"},
      {"unknown r-z axial force",
       edit("symmetry = [\"x=0\"]", "geometry = \"axisymmetric\"\nrz_axial_force = \"ring\""), 6,
       "numerics.rz_axial_force", "unknown value 'ring'"},
      {"bad geometry", edit("dx = \"5 mm\"", "dx = \"5 mm\"\ngeometry = \"spherical\""), 5,
       "numerics.geometry", "axisymmetric"},
      {"axisymmetric with an x plane",
       edit("dx = \"5 mm\"", "geometry = \"axisymmetric\"\ndx = \"5 mm\""), 6,
       "numerics.symmetry[0]", "a plane \"x=...\" cannot be given"},
      {"axisymmetric probe at r < 0", edit("symmetry = [\"x=0\"]", "geometry = \"axisymmetric\""),
       25, "probes[0].position", "x is the radius"},
      {"axisymmetric detonation off the axis",
       edit("point = [0, 0]", "point = [0.01, 0]")
           .replace(kBase.find("symmetry = [\"x=0\"]"), 18, "geometry = \"axisymmetric\""),
       22, "detonation.point", "off the axis"},
      // [output] probe_interval and revolve_sectors.
      {"probe interval zero",
       edit("interval = \"10 us\"", "interval = \"10 us\"\nprobe_interval = 0"), 28,
       "output.probe_interval", "must be positive"},
      {"probe interval wrong unit",
       edit("interval = \"10 us\"", "interval = \"10 us\"\nprobe_interval = \"1 mm\""), 28,
       "output.probe_interval", "expected a time"},
      {"probe interval beyond end",
       edit("interval = \"10 us\"", "interval = \"10 us\"\nprobe_interval = \"1 ms\""), 28,
       "output.probe_interval", "longer than end_time"},
      {"revolve in plane strain",
       edit("interval = \"10 us\"", "interval = \"10 us\"\nrevolve_sectors = 8"), 28,
       "output.revolve_sectors", "needs an axisymmetric scene"},
      {"revolve negative",
       edit("interval = \"10 us\"", "interval = \"10 us\"\nrevolve_sectors = -1"), 28,
       "output.revolve_sectors", "between 0 and 360"},
      {"revolve not an integer",
       edit("interval = \"10 us\"", "interval = \"10 us\"\nrevolve_sectors = 8.5"), 28,
       "output.revolve_sectors", "expected an integer"},
      {"unknown vtp compression",
       edit("interval = \"10 us\"", "interval = \"10 us\"\nvtp_compression = \"gzip\""), 28,
       "output.vtp_compression", "unknown value 'gzip'"},
      {"revolve without vtp",
       edit("interval = \"10 us\"", "interval = \"10 us\"\nvtp = false\nrevolve_sectors = 8")
           .replace(kBase.find("position = [-0.2, 0]"), 20, "position = [0.2, 0.0]")
           .replace(kBase.find("symmetry = [\"x=0\"]"), 18, "geometry = \"axisymmetric\""),
       29, "output.revolve_sectors", "output.vtp = false"},
      {"material table not a table",
       edit("[materials.water]\npreset = \"water\"", "[materials]\nwater = 3"), 9,
       "materials.water", "expected a table"},
  };
}

// Each case is refused with an InputError naming bad.toml, the line, the key and the fragment,
// the message starting with file:line.
void expectNamesFileLineAndKey(const std::vector<BadCase>& cases) {
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.what);
    try {
      parseCase(c.text, "bad.toml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      if (std::getenv("UNDEX_SHOW_MESSAGES")) std::printf("%s\n", e.what());
      EXPECT_EQ(e.file(), "bad.toml");
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_EQ(e.key(), c.key) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos) << e.what();
      const std::string where = c.line > 0 ? "bad.toml:" + std::to_string(c.line) : "bad.toml";
      EXPECT_EQ(std::string(e.what()).rfind(where, 0), 0u) << e.what();
    }
  }
}

TEST(CaseFile, BadCasesNameFileLineAndKey) {
  const auto cases = badCases();
  EXPECT_GE(cases.size(), 30u);
  expectNamesFileLineAndKey(cases);
}

// A small valid 3D case (octant of a charge in water); the 3D bad cases change one line of it.
const std::string k3d =
    "[case]\n"                                   // 1
    "end_time = \"20 us\"\n"                     // 2
    "[numerics]\n"                               // 3
    "geometry = \"3d\"\n"                        // 4
    "dx = \"10 mm\"\n"                           // 5
    "symmetry = [\"x=0\", \"y=0\", \"z>=0\"]\n"  // 6
    "[materials.tnt]\n"                          // 7
    "preset = \"tnt\"\n"                         // 8
    "[materials.water]\n"                        // 9
    "preset = \"water\"\n"                       // 10
    "[[bodies]]\n"                               // 11
    "name = \"charge\"\n"                        // 12
    "material = \"tnt\"\n"                       // 13
    "shape = \"sphere\"\n"                       // 14
    "radius = \"0.05 m\"\n"                      // 15
    "[[bodies]]\n"                               // 16
    "name = \"water\"\n"                         // 17
    "material = \"water\"\n"                     // 18
    "shape = \"box\"\n"                          // 19
    "min = [-0.2, -0.2, 0]\n"                    // 20
    "max = [0.2, 0.2, 0.2]\n"                    // 21
    "subtract_bodies = [\"charge\"]\n"           // 22
    "[detonation]\n"                             // 23
    "point = [0, 0, 0]\n"                        // 24
    "[[probes]]\n"                               // 25
    "name = \"p\"\n"                             // 26
    "position = [-0.1, -0.1, 0.05]\n"            // 27
    "[output]\n"                                 // 28
    "interval = \"10 us\"\n";                    // 29

std::string edit3d(const std::string& from, const std::string& to) {
  const std::string needle = from + "\n";
  const std::size_t at = k3d.find(needle);
  if (at == std::string::npos || k3d.find(needle, at + 1) != std::string::npos)
    throw std::logic_error("edit3d(): '" + from + "' is not a unique line of k3d");
  std::string s = k3d;
  s.replace(at, needle.size(), to + "\n");
  return s;
}

TEST(CaseFile, ThreeDimensionalSceneParses) {
  const Scene sc = parseCase(k3d, "octant.toml");
  EXPECT_EQ(sc.numerics.geometry, GeometryKind::ThreeD);
  ASSERT_EQ(sc.numerics.symmetry.size(), 3u);
  EXPECT_EQ(sc.numerics.symmetry[2].axis, 2);
  EXPECT_TRUE(sc.numerics.symmetry[2].keep_upper);   // "z>=0"
  EXPECT_FALSE(sc.numerics.symmetry[0].keep_upper);  // "x=0" keeps x <= 0
  EXPECT_EQ(sc.bodies[0].add[0].kind, Shape::Kind::Sphere);
  EXPECT_EQ(sc.bodies[1].add[0].max_m, Vec3(0.2, 0.2, 0.2));
  EXPECT_EQ(sc.probes[0].position_m, Vec3(-0.1, -0.1, 0.05));
  EXPECT_DOUBLE_EQ(sc.charge_radius_m, 0.05);  // the explosive sphere's
  EXPECT_TRUE(sc.analysis.shell_bodies.empty());
  // A pipe along x and a slab between two planes on one axis.
  std::string text = edit3d("shape = \"box\"\nmin = [-0.2, -0.2, 0]\nmax = [0.2, 0.2, 0.2]",
                            "shape = \"cylinder\"\naxis = \"x\"\nouter_radius = \"0.3 m\"\n"
                            "thickness = \"0.25 m\"\nspan = [\"-0.2 m\", \"0.2 m\"]");
  const std::string planes = "symmetry = [\"x=0\", \"y=0\", \"z>=0\"]";
  text.replace(text.find(planes), planes.size(), "symmetry = [\"z>=0\", \"z<=0.1\"]");
  const Scene pipe = parseCase(text, "pipe.toml");
  const Shape& s = pipe.bodies[1].add[0];
  EXPECT_EQ(s.kind, Shape::Kind::Cylinder);
  EXPECT_EQ(s.axis, 0);
  EXPECT_DOUBLE_EQ(s.inner_radius_m, 0.05);
  EXPECT_DOUBLE_EQ(s.axis_min_m, -0.2);
  EXPECT_TRUE(s.contains(Vec3(0.1, 0.0, 0.2)));    // r = 0.2 in the wall
  EXPECT_FALSE(s.contains(Vec3(0.1, 0.0, 0.01)));  // r = 0.01: the bore
  EXPECT_FALSE(s.contains(Vec3(0.25, 0.0, 0.2)));  // beyond the span
  ASSERT_EQ(pipe.numerics.symmetry.size(), 2u);
  // Cut plane and default regions in the cut's coordinates (x, z for a plane y = c).
  const Scene cut =
      parseCase(edit3d("interval = \"10 us\"", "interval = \"10 us\"\ncut = \"y=0\""), "cut.toml");
  EXPECT_EQ(cut.outputs.cut.axis, 1);
}

TEST(CaseFile, ThreeDimensionalBadCasesNameFileLineAndKey) {
  const std::vector<BadCase> cases = {
      {"plane shape in 3D", edit3d("shape = \"sphere\"", "shape = \"disk\""), 14, "bodies[0].shape",
       "'disk' is a plane shape"},
      {"3D shape in the plane",
       edit3d("geometry = \"3d\"\ndx = \"10 mm\"\nsymmetry = [\"x=0\", \"y=0\", \"z>=0\"]",
              "dx = \"10 mm\""),
       12, "bodies[0].shape", "'sphere' is a 3D shape"},
      {"2-component point in 3D", edit3d("point = [0, 0, 0]", "point = [0, 0]"), 24,
       "detonation.point", "expected a point [x, y, z]"},
      {"box min not below max", edit3d("max = [0.2, 0.2, 0.2]", "max = [0.2, 0.2, 0]"), 21,
       "bodies[1].max", "must exceed min in x, y and z"},
      {"cylinder without span",
       edit3d("shape = \"sphere\"\nradius = \"0.05 m\"",
              "shape = \"cylinder\"\nradius = \"0.05 m\""),
       11, "bodies[0].span", "the cylinder's extent along its axis"},
      {"radius and outer_radius",
       edit3d("radius = \"0.05 m\"", "radius = \"0.05 m\"\nouter_radius = \"0.06 m\""), 15,
       "bodies[0].radius", "not both"},
      {"slab planes on the same side",
       edit3d("symmetry = [\"x=0\", \"y=0\", \"z>=0\"]", "symmetry = [\"z>=0\", \"z>=0.1\"]"), 6,
       "numerics.symmetry[1]", "must bound a slab"},
      {"slab not a whole number of dx",
       edit3d("symmetry = [\"x=0\", \"y=0\", \"z>=0\"]", "symmetry = [\"z>=0\", \"z<=0.105\"]"), -1,
       "", ""},
      {"probe on the discarded side",
       edit3d("position = [-0.1, -0.1, 0.05]", "position = [-0.1, -0.1, -0.05]"), 27,
       "probes[0].position", "discarded side of a symmetry plane"},
      {"analysis in 3D", k3d + "[analysis]\nshells = []\n", 30, "analysis",
       "a 3D scene measures every pipe and box of a material with strength by itself"},
      {"cut in the plane", edit("interval = \"10 us\"", "interval = \"10 us\"\ncut = \"x=0\""), 28,
       "output.cut", "a cut plane is for 3D scenes"},
      {"polar lattice in 3D",
       edit3d("radius = \"0.05 m\"", "radius = \"0.05 m\"\nlattice = \"polar\""), 16,
       "bodies[0].lattice", "3D: 'cylinder', its rings in layers along the axis"},
  };
  std::vector<BadCase> parse_errors;
  for (const BadCase& c : cases)
    if (c.line >= 0) parse_errors.push_back(c);
  expectNamesFileLineAndKey(parse_errors);
  // A slab between planes 10.5 dx apart parses, but its lattice cannot put both planes between
  // layers: refused when the particles are built, naming the plane.
  const Scene slab = parseCase(cases[7].text, "slab.toml");
  try {
    buildParticles3d(slab);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "numerics.symmetry[1]");
    EXPECT_NE(std::string(e.what()).find("10.5 dx thick"), std::string::npos) << e.what();
  }
}

TEST(CaseFile, BadCaseFilesInFolder) {
  struct Row {
    const char* file;
    int line;
    const char* key;
    const char* fragment;
  } rows[] = {
      {"syntax_error.toml", 5, "", "TOML syntax error"},
      {"wrong_unit.toml", 6, "numerics.dx", "unit 'kg' is a mass; expected a length"},
      {"unknown_table.toml", 5, "numerix", "did you mean 'numerics'?"},
      {"inner_ge_outer.toml", 16, "bodies[0].inner_radius", "must be smaller than outer_radius"},
      {"detonation_outside.toml", 29, "detonation.point", "outside every explosive body"},
      {"revolve_plane_strain.toml", 33, "output.revolve_sectors", "needs an axisymmetric scene"},
  };
  for (const Row& r : rows) {
    SCOPED_TRACE(r.file);
    const std::string path = repo(std::string("tests/unit/bad_cases/") + r.file);
    try {
      loadCase(path);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), r.line) << e.what();
      EXPECT_EQ(e.key(), r.key) << e.what();
      EXPECT_NE(std::string(e.what()).find(r.fragment), std::string::npos) << e.what();
    }
  }
}

// An axisymmetric scene: the axis is the first mirror plane (keeping r ≥ 0), a plane z = c is
// kept, and the particles are rings at r = (i + ½) dx > 0 only, with their ring masses.
TEST(CaseFile, AxisymmetricSceneKeepsRPositive) {
  std::string text =
      edit("symmetry = [\"x=0\"]", "geometry = \"axisymmetric\"\nsymmetry = [\"y=0\"]");
  text.replace(text.find("position = [-0.2, 0]"), 20, "position = [0.2, -0.1]");
  const Scene sc = parseCase(text, "rz.toml");
  EXPECT_EQ(sc.numerics.geometry, GeometryKind::Axisymmetric);
  ASSERT_EQ(sc.numerics.symmetry.size(), 2u);
  EXPECT_EQ(sc.numerics.symmetry[0].axis, 0);
  EXPECT_TRUE(sc.numerics.symmetry[0].keep_upper);
  EXPECT_EQ(sc.numerics.symmetry[1].axis, 1);
  EXPECT_FALSE(sc.numerics.symmetry[1].keep_upper);
  const ParticleLattice lat = buildParticles(sc);
  double r_min = 1e9, z_max = -1e9;
  for (const Vec2& p : lat.position_m)
    r_min = std::min(r_min, p.x()), z_max = std::max(z_max, p.y());
  EXPECT_DOUBLE_EQ(r_min, 0.5 * sc.numerics.dx_m);  // the first ring half a spacing off the axis
  EXPECT_LT(z_max, 0.0);                            // and the plane z = 0 kept its side
  // A quarter disk of radius 0.5 m at dx = 5 mm: π 0.5² / 4 / dx² ≈ 7854 particles.
  EXPECT_NEAR(double(lat.size()), 7854.0, 0.02 * 7854.0);
}

TEST(CaseFile, MissingFileIsInputError) {
  try {
    loadCase("/nonexistent/case.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/case.toml");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(CaseFile, ClosestMatch) {
  EXPECT_EQ(closestMatch("kernal", {"kernel", "density", "cfl"}), "kernel");
  EXPECT_EQ(closestMatch("DX", {"dx", "cfl"}), "dx");
  EXPECT_EQ(closestMatch("zzzzzz", {"dx", "cfl"}), "");
  EXPECT_EQ(closestMatch("ab", {"xy"}), "");
}

TEST(CaseFile, OverridesAndOptions) {
  const std::string text = edit("preset = \"water\"",
                                "preset = \"water\"\nc0 = \"1480 m/s\"\ncavitation_pressure = "
                                "\"none\"\nrho0 = \"998 kg/m^3\"") +
                           "";
  Scene sc = parseCase(text, "o.toml");
  const Material& w = sc.materials[1];
  EXPECT_EQ(w.name, "water");
  EXPECT_DOUBLE_EQ(std::get<eos::MieGruneisen>(w.eos).c0, 1480.0);
  EXPECT_DOUBLE_EQ(std::get<eos::MieGruneisen>(w.eos).rho0, 998.0);
  EXPECT_DOUBLE_EQ(w.density0_kg_m3, 998.0);
  EXPECT_TRUE(std::isinf(w.p_min_pa));

  const std::string t2 =
      edit("preset = \"tnt\"", "preset = \"tnt\"\nE0 = \"6 GJ/m^3\"\nD = \"6.9 km/s\"");
  sc = parseCase(t2, "o.toml");
  EXPECT_NEAR(sc.materials[0].e0_J_kg, 6e9 / 1630.0, 1e-6);
  EXPECT_NEAR(std::get<eos::Jwl>(sc.materials[0].eos).e0, 6e9 / 1630.0, 1e-6);
  EXPECT_DOUBLE_EQ(sc.materials[0].detonation_speed_m_s, 6900.0);

  const std::string t3 = edit("dx = \"5 mm\"",
                              "dx = \"5 mm\"\nkernel = \"wendland_c2\"\ndensity = \"standard\"\n"
                              "density_weighted_stress = false\npair_precision = \"float32\"\n"
                              "gradient_correction = true\n"
                              "sort_interval = 5\nthreads = 2\nmax_steps = 1000") +
                         "mirror = true\npressure_region = {min = [-1, -1], max = [0, 1]}\n";
  sc = parseCase(t3, "o.toml");
  EXPECT_EQ(sc.numerics.kernel, KernelKind::WendlandC2);
  EXPECT_EQ(sc.numerics.density, DensityForm::StandardSumMj);
  EXPECT_FALSE(sc.numerics.density_weighted_stress);
  EXPECT_EQ(sc.numerics.pair_precision, PairPrecision::Float32);
  EXPECT_TRUE(sc.numerics.gradient_correction);
  EXPECT_EQ(sc.numerics.sort_interval, 5);
  EXPECT_EQ(sc.numerics.threads, 2);
  EXPECT_EQ(sc.numerics.max_steps, 1000);
  EXPECT_TRUE(sc.outputs.mirror_full_model);
  EXPECT_EQ(sc.outputs.pressure_region.kind, RenderRegion::Kind::Rectangle);

  // No [detonation]: mode none, accepted.
  const std::string t4 = edit("[detonation]\npoint = [0, 0]", "");
  sc = parseCase(t4, "o.toml");
  EXPECT_EQ(sc.detonation.mode, Detonation::Mode::None);
}

// [output] probe_interval (default 0: every step) and revolve_sectors (r–z only, default 0).
TEST(CaseFile, ProbeIntervalAndRevolvedSeries) {
  Scene sc = parseCase(kBase, "o.toml");
  EXPECT_EQ(sc.outputs.probe_interval_s, 0.0);
  EXPECT_EQ(sc.outputs.revolve_sectors, 0);
  sc = parseCase(edit("interval = \"10 us\"", "interval = \"10 us\"\nprobe_interval = \"0.5 us\""),
                 "o.toml");
  EXPECT_DOUBLE_EQ(sc.outputs.probe_interval_s, 0.5e-6);
  std::string rz =
      edit("interval = \"10 us\"", "interval = \"10 us\"\nrevolve_sectors = 24")
          .replace(kBase.find("symmetry = [\"x=0\"]"), 18, "geometry = \"axisymmetric\"");
  rz.replace(rz.find("position = [-0.2, 0]"), 20, "position = [0.2, 0.0]");
  sc = parseCase(rz, "o.toml");
  EXPECT_EQ(sc.outputs.revolve_sectors, 24);
}

// [output] vtp_compression: zlib (default) or lz4.
TEST(CaseFile, VtpCompression) {
  EXPECT_EQ(parseCase(kBase, "o.toml").outputs.vtp_compression, Outputs::Compression::ZLib);
  const Scene sc = parseCase(
      edit("interval = \"10 us\"", "interval = \"10 us\"\nvtp_compression = \"lz4\""), "o.toml");
  EXPECT_EQ(sc.outputs.vtp_compression, Outputs::Compression::LZ4);
}

// numerics.pair_kernel: "auto" (the default) runs the vector loop, which has every setting's
// physics (the conjugate solid gradients too); "scalar" and "vector" are taken as given.
TEST(CaseFile, PairKernelAutoTakesTheVectorLoop) {
  Scene sc = parseCase(kBase, "k.toml");
  EXPECT_EQ(sc.numerics.pair_kernel, PairKernel::Auto);
  EXPECT_TRUE(usesVectorPairLoop(sc.numerics));
  sc = parseCase(edit("dx = \"5 mm\"", "dx = \"5 mm\"\nsolid_gradient = \"quadratic\""), "k.toml");
  EXPECT_EQ(sc.numerics.pair_kernel, PairKernel::Auto);
  EXPECT_TRUE(usesVectorPairLoop(sc.numerics));
  sc = parseCase(edit("dx = \"5 mm\"",
                      "dx = \"5 mm\"\npair_kernel = \"vector\"\nsolid_gradient = \"quadratic\""),
                 "k.toml");
  EXPECT_TRUE(usesVectorPairLoop(sc.numerics));
  sc = parseCase(edit("dx = \"5 mm\"", "dx = \"5 mm\"\npair_kernel = \"scalar\""), "k.toml");
  EXPECT_FALSE(usesVectorPairLoop(sc.numerics));
  sc = parseCase(edit("dx = \"5 mm\"", "dx = \"5 mm\"\npair_kernel = \"vector\""), "k.toml");
  EXPECT_TRUE(usesVectorPairLoop(sc.numerics));
}

// numerics.solid_gradient and solid_kernel: a scene with a material with strength, in plane
// strain or 3D, gets the quadratic solid gradient with Wendland C2 solid pairs by default (the
// form that bends a plate 4 particles thick within 5 %); without strength, or in r–z, "kernel".
TEST(CaseFile, SolidGradientDefaults) {
  const std::string steel = "[materials.steel]\npreset = \"steel\"\n[detonation]";
  Scene sc = parseCase(kBase, "k.toml");  // no strength
  EXPECT_EQ(sc.numerics.solid_gradient, SolidGradient::Kernel);
  EXPECT_FALSE(sc.numerics.solid_kernel.has_value());
  sc = parseCase(edit("[detonation]", steel), "k.toml");
  EXPECT_EQ(sc.numerics.solid_gradient, SolidGradient::Quadratic);
  EXPECT_EQ(sc.numerics.kernel, KernelKind::CubicSpline);  // the water's and the products'
  EXPECT_EQ(solidKernel(sc.numerics), KernelKind::WendlandC2);
  // Given values are kept.
  std::string text = edit("[detonation]", steel);
  text.replace(text.find("dx = \"5 mm\"\n"), 11, "dx = \"5 mm\"\nsolid_gradient = \"kernel\"\n");
  sc = parseCase(text, "k.toml");
  EXPECT_EQ(sc.numerics.solid_gradient, SolidGradient::Kernel);
  EXPECT_FALSE(sc.numerics.solid_kernel.has_value());
  text = edit("[detonation]", steel);
  text.replace(text.find("dx = \"5 mm\"\n"), 11,
               "dx = \"5 mm\"\nsolid_kernel = \"cubic_spline\"\n");
  sc = parseCase(text, "k.toml");
  EXPECT_EQ(sc.numerics.solid_gradient, SolidGradient::Quadratic);
  EXPECT_EQ(solidKernel(sc.numerics), KernelKind::CubicSpline);
  // r–z: the kernel form only, also with steel.
  text = edit("symmetry = [\"x=0\"]", "geometry = \"axisymmetric\"");
  text.replace(text.find("[detonation]"), 12, steel);
  text.replace(text.find("position = [-0.2, 0]"), 20, "position = [0.2, 0]");  // r ≥ 0
  sc = parseCase(text, "k.toml");
  EXPECT_EQ(sc.numerics.solid_gradient, SolidGradient::Kernel);
  EXPECT_FALSE(sc.numerics.solid_kernel.has_value());
}

// numerics.solid_dt_bound: the row sum unless given.
TEST(CaseFile, SolidDtBound) {
  Scene sc =
      parseCase(edit("dx = \"5 mm\"", "dx = \"5 mm\"\nsolid_gradient = \"quadratic\""), "k.toml");
  EXPECT_EQ(sc.numerics.solid_dt_bound, SolidDtBound::RowSum);
  sc =
      parseCase(edit("dx = \"5 mm\"",
                     "dx = \"5 mm\"\nsolid_gradient = \"quadratic\"\nsolid_dt_bound = \"two_hop\""),
                "k.toml");
  EXPECT_EQ(sc.numerics.solid_dt_bound, SolidDtBound::TwoHop);
}

// numerics.solid_kernel: the strong pairs' kernel, Wendland C2 unless given.
TEST(CaseFile, SolidKernel) {
  Scene sc =
      parseCase(edit("dx = \"5 mm\"", "dx = \"5 mm\"\nsolid_gradient = \"quadratic\""), "k.toml");
  EXPECT_EQ(solidKernel(sc.numerics), KernelKind::WendlandC2);
  sc = parseCase(
      edit("dx = \"5 mm\"", "dx = \"5 mm\"\nkernel = \"wendland_c2\"\nsolid_gradient = \"linear\""),
      "k.toml");
  EXPECT_EQ(solidKernel(sc.numerics), KernelKind::WendlandC2);
  sc = parseCase(edit("dx = \"5 mm\"",
                      "dx = \"5 mm\"\nsolid_gradient = "
                      "\"quadratic\"\nsolid_kernel = \"cubic_spline\""),
                 "k.toml");
  EXPECT_EQ(sc.numerics.kernel, KernelKind::CubicSpline);
  EXPECT_EQ(solidKernel(sc.numerics), KernelKind::CubicSpline);
}

// Errors found when the scene is built rather than parsed: overlapping bodies and particle
// counts estimated (before anything is allocated) above the limit.
TEST(CaseFile, BuildErrorsNameFileLineAndKey) {
  const Scene overlap = parseCase(edit("subtract_bodies = [\"charge\"]", ""), "bad.toml");
  try {
    buildParticles(overlap);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 15) << e.what();
    EXPECT_EQ(e.key(), "bodies[1]");
    EXPECT_NE(std::string(e.what()).find("bodies 'charge' and 'water' overlap near"),
              std::string::npos)
        << e.what();
  }
  const Scene huge = parseCase(edit("dx = \"5 mm\"", "dx = \"0.05 mm\""), "bad.toml");
  try {
    checkParticleBudget(huge, /*force=*/false);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4) << e.what();
    EXPECT_EQ(e.key(), "numerics.dx");
    EXPECT_NE(std::string(e.what()).find("pass --force"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("GB of memory"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(checkParticleBudget(huge, /*force=*/true));
  EXPECT_NO_THROW(checkParticleBudget(parseCase(kBase, "ok.toml"), false));
}

// ---------------------------------------------------------------------------------------------
// Good files

TEST(CaseFile, EveryFileInCasesParses) {
  int n = 0;
  for (const auto& entry : fs::recursive_directory_iterator(repo("cases"))) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    Scene sc;
    ASSERT_NO_THROW(sc = loadCase(entry.path().string())) << [&] {
      try {
        loadCase(entry.path().string());
      } catch (const std::exception& e) {
        return std::string(e.what());
      }
      return std::string();
    }();
    EXPECT_FALSE(sc.bodies.empty());
    EXPECT_GT(estimateParticleCount(sc).particles, 0);
    ++n;
  }
  EXPECT_GE(n, 8);
}

TEST(CaseFile, PaperScenesAsSpecified) {
  const Scene sh = loadCase(repo("cases/single_hull.toml"));
  EXPECT_EQ(sh.name, "single_hull");
  EXPECT_DOUBLE_EQ(sh.numerics.dx_m, 0.005);
  EXPECT_DOUBLE_EQ(sh.numerics.end_time_s, 1.6e-3);
  ASSERT_EQ(sh.numerics.symmetry.size(), 1u);
  EXPECT_EQ(sh.numerics.symmetry[0].axis, 0);
  ASSERT_EQ(sh.bodies.size(), 3u);
  EXPECT_EQ(sh.bodies[0].case_line, 29);
  EXPECT_EQ(sh.bodies[0].lattice, Body::Lattice::Polar);
  EXPECT_NEAR(sh.bodies[0].add[0].inner_radius_m, 3.5, 1e-12);
  EXPECT_EQ(sh.detonation.mode, Detonation::Mode::Programmed);
  EXPECT_EQ(sh.detonation.point_m, Vec3(0.0, -3.628, 0.0));
  ASSERT_EQ(sh.probes.size(), 4u);
  EXPECT_EQ(sh.probes[1].name, "B");
  EXPECT_EQ(sh.probes[1].position_m, Vec3(-0.3285, -3.504, 0.0));
  EXPECT_EQ(sh.probes[1].case_line, 70);
  // The water is trimmed to 3 m around the charge (what the waves reach by 1.6 ms).
  ASSERT_EQ(sh.bodies[2].within.size(), 1u);
  EXPECT_EQ(sh.bodies[2].within[0].center_m, Vec3(0.0, -3.628, 0.0));
  EXPECT_DOUBLE_EQ(sh.bodies[2].within[0].radius_m, 3.0);
  EXPECT_EQ(sh.probes[0].quantity, "displacement");
  // Charge touches the shell: its top is at the shell's outer radius.
  EXPECT_NEAR(sh.bodies[1].add[0].center_m.y() + sh.bodies[1].add[0].radius_m, -3.528, 1e-12);

  const Scene d25 = loadCase(repo("cases/double_hull_25.toml"));
  ASSERT_EQ(d25.bodies.size(), 5u);
  ASSERT_TRUE(d25.bodies[2].fill_below_y_m.has_value());
  EXPECT_NEAR(*d25.bodies[2].fill_below_y_m, -2.763017, 5e-7);  // fill = 25 % of the whole gap
  ASSERT_TRUE(d25.bodies[2].fill.has_value());
  EXPECT_EQ(d25.bodies[2].fill->reading, Body::Fill::Reading::WholeGap);
  const Scene d0 = loadCase(repo("cases/double_hull_0.toml"));
  EXPECT_EQ(d0.bodies.size(), 4u);
  const Scene d100 = loadCase(repo("cases/double_hull_100.toml"));
  EXPECT_FALSE(d100.bodies[2].fill_below_y_m.has_value());
  const Scene ff = loadCase(repo("cases/free_field.toml"));
  EXPECT_DOUBLE_EQ(ff.numerics.dx_m, 0.01);
  ASSERT_EQ(ff.probes.size(), 2u);
  EXPECT_NEAR((ff.probes[0].position_m - ff.detonation.point_m).norm(), 1.5, 1e-12);
  EXPECT_NEAR((ff.probes[1].position_m - ff.detonation.point_m).norm(), 2.0, 1e-12);
}

TEST(CaseFile, SchemaExampleParses) {
  const std::string doc = readFile(repo("src/case/SCHEMA.md"));
  const std::size_t b = doc.find("```toml\n");
  ASSERT_NE(b, std::string::npos);
  const std::size_t e = doc.find("```", b + 8);
  ASSERT_NE(e, std::string::npos);
  const Scene sc = parseCase(doc.substr(b + 8, e - b - 8), "SCHEMA.md");
  EXPECT_EQ(sc.bodies.size(), 3u);
  EXPECT_DOUBLE_EQ(sc.materials[2].failure.plastic_strain_limit, 0.25);
}

// Johnson–Cook damage with a reference strain rate of its own (SCHEMA's Weldox 460 E example).
TEST(CaseFile, JohnsonCookDamageConstantsAndReferenceRate) {
  const Scene sc = parseCase(
      edit("preset = \"water\"",
           "preset = \"water\"\n[materials.steel]\npreset = \"steel\"\nfailure = \"johnson_cook\"\n"
           "D1 = 0.0705\nD2 = 1.732\nD3 = -0.54\nD4 = -0.015\nD5 = 0\n"
           "failure_strain_rate0 = \"5e-4 /s\""),
      "jc.toml");
  const failure::Params& f = sc.materials[2].failure;
  EXPECT_EQ(f.model, failure::Model::JohnsonCookDamage);
  EXPECT_DOUBLE_EQ(f.D2, 1.732);
  EXPECT_DOUBLE_EQ(f.D4, -0.015);
  EXPECT_DOUBLE_EQ(f.strain_rate0, 5e-4);
  // ε_f at σ* = 1/3 (uniaxial tension), ε̇ = 1e4 /s: (0.0705 + 1.732 e^(−0.18)) (1 − 0.015 ln 2e7)
  EXPECT_NEAR(failure::jcFractureStrain(f, 1.0 / 3.0, 1e4, 0.0),
              (0.0705 + 1.732 * std::exp(-0.18)) * (1 - 0.015 * std::log(2e7)), 1e-12);
  EXPECT_THROW(
      parseCase(edit("preset = \"water\"", "preset = \"water\"\nfailure_strain_rate0 = \"0 /s\""),
                "jc.toml"),
      InputError);
}

TEST(CaseFile, DefaultCaseIsEmbeddedAndSmall) {
  EXPECT_EQ(std::string(kDefaultCaseToml), readFile(repo("cases/default.toml")))
      << "regenerate src/case/default_case.hpp from cases/default.toml";
  const Scene sc = parseCase(kDefaultCaseToml, "<built-in>");
  const ParticleLattice p = buildParticles(sc);
  std::printf("default case: %zu particles, end time %.0f us\n", p.size(),
              sc.numerics.end_time_s * 1e6);
  EXPECT_GE(p.size(), 20000u);
  EXPECT_LE(p.size(), 40000u);
}

// ---------------------------------------------------------------------------------------------
// Fuzz: 2000 seeded mutations of cases/single_hull.toml; parseCase returns a Scene or throws
// InputError, nothing else.

std::string mutate(std::string s, std::mt19937& rng) {
  auto pick = [&](std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  };
  const int n_mut = 1 + static_cast<int>(pick(3));
  for (int k = 0; k < n_mut && !s.empty(); ++k) {
    switch (pick(7)) {
      case 0:  // flip a byte
        s[pick(s.size())] = static_cast<char>(pick(256));
        break;
      case 1: {  // delete a range
        const std::size_t at = pick(s.size());
        s.erase(at, 1 + pick(std::min<std::size_t>(40, s.size() - at)));
        break;
      }
      case 2: {  // duplicate a line
        const std::size_t at = s.rfind('\n', pick(s.size()));
        const std::size_t b = at == std::string::npos ? 0 : at + 1;
        const std::size_t e = s.find('\n', b);
        const std::string line =
            s.substr(b, e == std::string::npos ? std::string::npos : e - b + 1);
        s.insert(b, line);
        break;
      }
      case 3: {  // swap two numbers (digit runs)
        std::vector<std::pair<std::size_t, std::size_t>> runs;
        for (std::size_t i = 0; i < s.size();) {
          if (std::isdigit(static_cast<unsigned char>(s[i]))) {
            std::size_t j = i;
            while (j < s.size() && (std::isdigit(static_cast<unsigned char>(s[j])) || s[j] == '.'))
              ++j;
            runs.emplace_back(i, j - i);
            i = j;
          } else {
            ++i;
          }
        }
        if (runs.size() < 2) break;
        auto a = runs[pick(runs.size())], b = runs[pick(runs.size())];
        if (a.first > b.first) std::swap(a, b);
        if (a.first + a.second > b.first) break;
        const std::string sa = s.substr(a.first, a.second), sb = s.substr(b.first, b.second);
        s.replace(b.first, b.second, sa);
        s.replace(a.first, a.second, sb);
        break;
      }
      case 4: {  // insert a TOML-significant character
        static const char chars[] = "[]{}=\"',.-+0123456789e#\n \\";
        s.insert(s.begin() + static_cast<long>(pick(s.size())), chars[pick(sizeof chars - 1)]);
        break;
      }
      case 5: {  // replace a digit with an extreme value
        const std::size_t at = s.find_first_of("0123456789", pick(s.size()));
        static const char* vals[] = {
            "0", "-1", "1e308", "1e-308", "nan", "inf", "99999999999999999999"};
        if (at != std::string::npos) s.replace(at, 1, vals[pick(7)]);
        break;
      }
      default: {  // bit flip
        s[pick(s.size())] ^= static_cast<char>(1 << pick(8));
        break;
      }
    }
  }
  return s;
}

TEST(CaseFile, FuzzMutationsOnlyEverThrowInputError) {
  const std::string original = readFile(repo("cases/single_hull.toml"));
  ASSERT_FALSE(original.empty());
  std::mt19937 rng(20240611u);
  int accepted = 0, rejected = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 2000; ++i) {
    const std::string text = mutate(original, rng);
    try {
      const Scene sc = parseCase(text, "fuzz.toml");
      EXPECT_FALSE(sc.bodies.empty());
      ++accepted;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "fuzz.toml");
      ++rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "mutation " << i << " threw a non-InputError: " << e.what() << "\n" << text;
    } catch (...) {
      ADD_FAILURE() << "mutation " << i << " threw a non-exception\n" << text;
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("fuzz: %d accepted, %d rejected with InputError, %.2f s\n", accepted, rejected, secs);
  EXPECT_GT(rejected, 0);
  EXPECT_LT(secs, 10.0);
}

// Fuzz the whole set-up (parse, particle budget, lattice) on mutations of the small base case:
// every mutation either builds or throws InputError. The budget check keeps mutated dx values
// from allocating absurd lattices, as in `undex run`.
TEST(CaseFile, FuzzMutationsBuildOrThrowInputError) {
  std::mt19937 rng(7u);
  int built = 0, rejected = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 1000; ++i) {
    const std::string text = mutate(kBase, rng);
    try {
      const Scene sc = parseCase(text, "fuzz.toml");
      checkParticleBudget(sc, false, 60000);
      const ParticleLattice lat = buildParticles(sc);
      EXPECT_GT(lat.size(), 0u);
      ++built;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "fuzz.toml");
      ++rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "mutation " << i << " threw a non-InputError: " << e.what() << "\n" << text;
    } catch (...) {
      ADD_FAILURE() << "mutation " << i << " threw a non-exception\n" << text;
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("build fuzz: %d built, %d rejected with InputError, %.2f s\n", built, rejected, secs);
  EXPECT_GT(built, 0);
  EXPECT_GT(rejected, 0);
}

// ---------------------------------------------------------------------------------------------
// The interlayer fill (`fill = {fraction, reading}` on an annulus body)

// A small double hull: an annulus gap between r = 0.30 and 0.50 m filled by a body with a `fill`
// (line 21), trimmed to 0.4 m about the charge at (0, -0.6).
const std::string kFillBase =
    "[case]\n"                                                             // 1
    "end_time = \"100 us\"\n"                                              // 2
    "[numerics]\n"                                                         // 3
    "dx = \"5 mm\"\n"                                                      // 4
    "symmetry = [\"x=0\"]\n"                                               // 5
    "[materials.tnt]\n"                                                    // 6
    "preset = \"tnt\"\n"                                                   // 7
    "[materials.water]\n"                                                  // 8
    "preset = \"water\"\n"                                                 // 9
    "[[bodies]]\n"                                                         // 10
    "name = \"charge\"\n"                                                  // 11
    "material = \"tnt\"\n"                                                 // 12
    "shape = \"disk\"\n"                                                   // 13
    "center = [0, -0.6]\n"                                                 // 14
    "radius = \"0.05 m\"\n"                                                // 15
    "[[bodies]]\n"                                                         // 16
    "name = \"gap\"\n"                                                     // 17
    "material = \"water\"\n"                                               // 18
    "shape = \"annulus\"\n"                                                // 19
    "inner_radius = 0.3\nouter_radius = 0.5\n"                             // 20, 21
    "fill = { fraction = 0.25, reading = \"modelled\" }\n"                 // 22
    "within = [{ shape = \"disk\", center = [0, -0.6], radius = 0.4 }]\n"  // 23
    "[detonation]\n"                                                       // 24
    "point = [0, -0.6]\n";                                                 // 25

std::string fillEdit(const std::string& from, const std::string& to) {
  const std::size_t at = kFillBase.find(from);
  if (at == std::string::npos || kFillBase.find(from, at + 1) != std::string::npos)
    throw std::logic_error("fillEdit(): '" + from + "' is not unique in kFillBase");
  std::string s = kFillBase;
  s.replace(at, from.size(), to);
  return s;
}

TEST(CaseFile, FillReadingsParseAndApply) {
  const Scene sc = parseCase(kFillBase, "fill.toml");
  const Body& gap = sc.bodies[1];
  ASSERT_TRUE(gap.fill.has_value());
  EXPECT_EQ(gap.fill->reading, Body::Fill::Reading::Modelled);
  EXPECT_DOUBLE_EQ(gap.fill->fraction, 0.25);
  ASSERT_TRUE(gap.fill_below_y_m.has_value());  // `within` after `fill` in the file: still used
  Body region = gap;
  region.fill.reset(), region.fill_below_y_m.reset();
  const BodyAreaProfile profile(region, sc.numerics.symmetry);
  EXPECT_NEAR(profile.areaBelow(*gap.fill_below_y_m), 0.25 * profile.total(), 1e-9);
  EXPECT_NO_THROW(buildParticles(sc));
  const Scene whole = parseCase(fillEdit("\"modelled\"", "\"whole_gap\""), "fill.toml");
  EXPECT_NEAR(*whole.bodies[1].fill_below_y_m, fillLevelForFraction(0.3, 0.5, 0.25), 1e-12);
  const Scene inner = parseCase(fillEdit("\"modelled\"", "\"layer_inner\""), "fill.toml");
  EXPECT_NEAR(inner.bodies[1].add[0].radius_m, 0.35, 1e-12);
  EXPECT_FALSE(inner.bodies[1].fill_below_y_m.has_value());
  const Scene outer = parseCase(fillEdit("\"modelled\"", "\"layer_outer\""), "fill.toml");
  EXPECT_NEAR(outer.bodies[1].add[0].inner_radius_m, 0.45, 1e-12);
  EXPECT_NO_THROW(buildParticles(outer));
}

TEST(CaseFile, FillBadValuesNameFileLineAndKey) {
  const std::vector<BadCase> cases = {
      {"fraction above 1", fillEdit("fraction = 0.25", "fraction = 1.5"), 22,
       "bodies[1].fill.fraction", "within (0, 1]"},
      {"negative fraction", fillEdit("fraction = 0.25", "fraction = -0.1"), 22,
       "bodies[1].fill.fraction", "within (0, 1]"},
      {"fraction 0", fillEdit("fraction = 0.25", "fraction = 0"), 22, "bodies[1].fill.fraction",
       "leave the body out"},
      {"fraction with a unit", fillEdit("fraction = 0.25", "fraction = \"25 %\""), 22,
       "bodies[1].fill.fraction", "unit"},
      {"fraction missing", fillEdit("fraction = 0.25, ", ""), 22, "bodies[1].fill.fraction",
       "missing required key"},
      {"unknown reading", fillEdit("\"modelled\"", "\"modeled\""), 22, "bodies[1].fill.reading",
       "did you mean 'modelled'?"},
      {"reading missing", fillEdit(", reading = \"modelled\"", ""), 22, "bodies[1].fill.reading",
       "missing required key"},
      {"unknown key in fill", fillEdit("reading =", "side = \"inner\", reading ="), 22,
       "bodies[1].fill.side", "unknown key"},
      {"fill not a table",
       fillEdit("fill = { fraction = 0.25, reading = \"modelled\" }", "fill = 0.25"), 22,
       "bodies[1].fill", "expected an inline table"},
      {"fill on a disk",
       fillEdit("shape = \"annulus\"\ninner_radius = 0.3\nouter_radius = 0.5",
                "shape = \"disk\"\ncenter = [0, -0.45]\nradius = 0.1"),
       22, "bodies[1].fill", "needs shape = \"annulus\""},
      {"fill and fill_below_y", fillEdit("fill =", "fill_below_y = \"0.1 m\"\nfill ="), 23,
       "bodies[1].fill", "give only one of 'fill'"},
      {"misspelt key", fillEdit("fill =", "fil ="), 22, "bodies[1].fil", "did you mean 'fill'?"},
      {"layer thinner than 3 dx",
       fillEdit("fraction = 0.25, reading = \"modelled\"",
                "fraction = 0.05, reading = \"layer_inner\""),
       16, "bodies[1]", "particles across"},
  };
  expectNamesFileLineAndKey(cases);
  // A fill in an axisymmetric scene.
  std::string rz = fillEdit("symmetry = [\"x=0\"]", "geometry = \"axisymmetric\"");
  try {
    parseCase(rz, "bad.toml");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "bodies[1].fill") << e.what();
    EXPECT_NE(std::string(e.what()).find("plane strain"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace undex
