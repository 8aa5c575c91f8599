// `undex study speed-accuracy` and `undex study stability`: the verification problems
// (src/verification/problems.hpp) over resolutions and method choices; `undex study damage`: the
// hull scenes' damage metrics over failure models, methods and dx (app/damage_study.hpp). Writes
// CSV and PNG charts under the output folder (default output/study); measures, never fails on a
// finding. `undex study axisymmetric`: the r–z verifications (app/axisymmetric_study.hpp).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace undex::app {

struct StudyOptions {
  std::string which;  // "speed-accuracy", "stability", "damage" or "axisymmetric"
  std::filesystem::path output = "output/study";
  bool quick = false;             // fewer resolutions (for the smoke test)
  std::vector<std::string> only;  // problems (speed-accuracy) or sweeps (stability); empty: all
  // `damage` only. `only` there names hulls (single_hull, double_hull_100) and/or settings.
  double resolution = 2.0;                // dx × this for the settings' comparison (10 mm)
  std::vector<double> resolutions{2, 1};  // the baseline's resolution axis (dx 10 and 5 mm)
  std::string end_time;                   // replaces the cases' 1.6 ms (the smoke test's 20 µs)
  int threads = 0;                        // OpenMP threads of each run (0: all)
  // A folder of earlier `undex run`s (e.g. scripts/paper_study.sh's output root): its
  // <case> folders count as the baseline at the dx they were run at, instead of running again.
  std::filesystem::path reuse;
  bool collect_only = false;  // run nothing: table and charts of the runs already finished
};

int runStudy(const StudyOptions& options);

}  // namespace undex::app
