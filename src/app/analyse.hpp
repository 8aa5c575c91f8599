// `undex analyse output/<case>`: the damage metrics (damage.csv and plots) computed again from a
// run's .vtp series, e.g. for a run made before the metrics existed or with other [analysis]
// settings. The σ_A/σ_B partition then sees the peak pressure at output times only (a run
// samples it every step), so those two columns are lower bounds; the README says so.
#pragma once
#include <filesystem>

namespace undex::app {

int analyseSeries(const std::filesystem::path& folder);

}  // namespace undex::app
