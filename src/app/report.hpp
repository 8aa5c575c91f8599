// `undex report output/<case>...`: reads each run's case.toml, damage.csv and probes.csv and
// writes report.md with our values next to the paper's quoted ones, the paper's qualitative
// orderings checked, the free-field comparison, and comparison figures (≈ paper Fig. 3, 8–11).
// A folder that does not exist or holds no finished run is reported as "not run".
#pragma once
#include <filesystem>
#include <vector>

namespace undex::app {

struct ReportOptions {
  std::vector<std::filesystem::path> folders;  // output/<case> folders of runs
  std::filesystem::path output_dir = ".";      // report.md and report_*.png go here
  double compare_time_s = 1.6e-3;              // the paper quotes K, N at t ≈ 1.6 ms
};

// Writes the report; returns the process exit code (0; 1 if the output cannot be written).
int writeReport(const ReportOptions& options);

}  // namespace undex::app
