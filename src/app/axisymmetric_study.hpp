// `undex study axisymmetric`: the r–z verifications as a record (the report's section on them).
// The spherical TNT charges in free-field water (cases/free_field_sphere_1kg.toml at 0.5–2.0 m,
// cases/free_field_sphere_51kg.toml at 1.5 m and 2.0 m) against the converged 1D spherical
// reference and the Cole and Zamyshlyayev formulas, and the Taylor bar
// (cases/taylor_bar_4340.toml) over resolutions against Johnson & Cook's specimen. The same
// functions as the verification tests (verification::freeFieldSphericalCharge, taylorBar), at
// the tests' settings. Each part (sphere_1kg, sphere_51kg, taylor) writes its table and CSV,
// axisymmetric_<part>.md / .csv, and its charts: axisymmetric_<case>_<r>m.png (pressure
// histories), axisymmetric_taylor_convergence.png, axisymmetric_taylor_profile.png;
// axisymmetric.md joins the parts' tables found in the output folder, so `--only` runs one part
// again and keeps the others. `--quick` runs everything coarse (for the smoke test: the numbers
// are not converged).
#pragma once
#include "app/study.hpp"

namespace undex::app {

int axisymmetricStudy(const StudyOptions& options);

}  // namespace undex::app
