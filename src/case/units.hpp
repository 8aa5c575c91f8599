// Quantities with units in case files. A value is either a plain number, taken as SI, or a
// string "<number> <unit>" such as "5 mm", "1.6 ms", "2 GPa", "7830 kg/m^3", "480 µs". Units are
// products and quotients of SI symbols with SI prefixes (T G M k c m u/µ n p) and integer powers:
// "kg/m^3", "kg/m³", "J/(kg K)", "J/kg/K", "m*s^-1". Each case-file key expects one dimension;
// a unit of another dimension or an unknown unit is an InputError naming file, line and key.
#pragma once
#include <string>

namespace undex::units {

enum class Dimension {
  Dimensionless,
  Length,          // m
  Time,            // s
  Mass,            // kg
  Temperature,     // K
  Pressure,        // Pa (also energy per volume, e.g. JWL E0 in J/m³)
  Density,         // kg/m³
  Velocity,        // m/s
  SpecificEnergy,  // J/kg
  SpecificHeat,    // J/(kg K)
  Rate,            // 1/s
};

// "a length", "a pressure", ... for messages.
std::string dimensionName(Dimension d);
// A few accepted units of the dimension, e.g. "m, mm, cm, km" (for messages and docs).
std::string exampleUnits(Dimension d);

// Parses "<number>[ ]<unit>" and returns the value in SI units. The unit may be left out only
// for a dimensionless quantity (a plain TOML number, not a string, is SI for any dimension).
// Errors (not a number, unknown unit, wrong dimension, not finite) throw InputError(file, line,
// key, ...) whose message quotes the text and the units expected.
double parseQuantity(const std::string& text, Dimension expected, const std::string& file, int line,
                     const std::string& key);

}  // namespace undex::units
