// `undex study damage`: the paper's damage metrics at the end time (crevasse K, the lost length,
// deflections N_A and N_B, plastic-zone radius H, the failed fraction) of the single hull and the
// full-interlayer double hull, against the failure model, the solid gradient, the kernel and dx.
// One factor at a time: every setting at the base resolution, the baseline (the case files' own
// settings) at each resolution of the list. Runs go to <output>/damage_runs/ and a finished one
// is not run again, so an interrupted study continues where it stopped. Writes damage.csv,
// damage.md (the table and which settings reproduce the paper's K ≈ 8, N_A = 2.5, N_B = 2.0)
// and one chart per hull and metric.
#pragma once
#include "app/study.hpp"

namespace undex::app {

int damageStudy(const StudyOptions& options);

}  // namespace undex::app
