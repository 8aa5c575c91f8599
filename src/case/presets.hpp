// Built-in material presets: parameter sets with their sources, referred to by name from case
// files ([materials.<name>] preset = "..."), then overridden key by key (src/case/case_file).
//
// Pressures are gauge, relative to 1 atm, for the condensed materials (water, steel, TNT): p = 0
// at (ρ0, e0). The ideal gas is the exception (p is absolute there; air at 1 atm).
#pragma once
#include <string>
#include <vector>

#include "materials/material.hpp"

namespace undex {

// The preset called `name` (tnt, water, steel, steel_4340, air, ideal_gas, stiffened_water).
// Throws InputError (no file, key "preset") for an unknown name.
Material materialPreset(const std::string& name);

// Names accepted by materialPreset, in a stable order (for messages and docs).
const std::vector<std::string>& materialPresetNames();

}  // namespace undex
