// The default scene, embedded so that `undex run` with no argument works anywhere. Identical to
// cases/default.toml (tests/unit/test_case_file.cpp checks it); parse it with
// parseCase(kDefaultCaseToml, "<built-in>").
#pragma once

namespace undex {

inline constexpr const char* kDefaultCaseToml =
    R"toml(# Default scene (`undex run` with no argument; embedded as kDefaultCaseToml in
# src/case/default_case.hpp, kept identical by a unit test): a small TNT charge against a
# 12 mm steel plate, water below, void above; coarse dx = 2 mm, about 28 000 particles; runs in
# one to two minutes on one core. Shows the plate bulging and thinning over the charge and the
# shock running through the water. Half model (x < 0 kept). Schema: src/case/SCHEMA.md.

[case]
name = "default"
end_time = "150 us"
charge_radius = "30 mm"

[numerics]
dx = "2 mm"
h_over_dx = 1.3
symmetry = ["x=0"]

[materials.tnt]
preset = "tnt"

[materials.water]
preset = "water"

[materials.steel]
preset = "steel"

[[bodies]]
name = "plate"
material = "steel"
shape = "rectangle"
min = [-0.35, 0.0]
max = [0.0, 0.012]

[[bodies]]
name = "charge"
material = "tnt"
shape = "disk"
center = [0.0, -0.03]
radius = "30 mm"

[[bodies]]
name = "water"
material = "water"
shape = "rectangle"
min = [-0.35, -0.3]
max = [0.0, 0.0]
subtract_bodies = ["charge"]

[detonation]
mode = "programmed"
point = [0.0, -0.03]

[[probes]]
name = "plate_centre"
position = [0.0, 0.011]
quantity = "displacement"

[[probes]]
name = "water_0.1m"
position = [-0.1, -0.03]
quantity = "pressure"

[output]
interval = "10 us"
mirror = true
pressure_region = { center = [0.0, -0.03], radius = "0.25 m" }
pressure_range = ["0 GPa", "2 GPa"]
strain_region = { min = [-0.15, -0.03], max = [0.0, 0.05] }
strain_range = [0.0, 0.3]
montage_times = ["20 us", "50 us", "100 us", "150 us"]
)toml";

}  // namespace undex
