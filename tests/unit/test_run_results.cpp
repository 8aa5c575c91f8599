// Reading back finished runs (app/run_results): the interpolation the report compares runs with,
// and the crevasse growth rate of the paper's Fig. 9 claim. Exact answers on hand-made series.
#include <gtest/gtest.h>

#include <cmath>

#include "app/run_results.hpp"

namespace undex::app {
namespace {

TEST(RunResults, ValueAtInterpolatesAndSaysWhenTheSeriesEndedEarly) {
  const TimeSeries s{{0.0, 1.0, 2.0}, {0.0, 4.0, 6.0}};
  EXPECT_DOUBLE_EQ(valueAt(s, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(valueAt(s, 1.5), 5.0);
  bool early = false;
  EXPECT_DOUBLE_EQ(valueAt(s, 2.0, &early), 6.0);
  EXPECT_FALSE(early);
  EXPECT_DOUBLE_EQ(valueAt(s, 3.0, &early), 6.0);
  EXPECT_TRUE(early);
  EXPECT_TRUE(std::isnan(valueAt(TimeSeries{}, 1.0)));
}

TEST(RunResults, GrowthRateCountsFromWhenTheCrevasseOpened) {
  // Closed at 1 ms, then 2 per ms: the rate at 3 ms is 4 / 2 ms, not 4 / 3 ms.
  const TimeSeries late{{0.0, 1e-3, 2e-3, 3e-3}, {0.0, 0.0, 2.0, 4.0}};
  EXPECT_DOUBLE_EQ(growthRateSinceOpening(late, 3e-3), 4.0 / 2e-3);
  EXPECT_DOUBLE_EQ(growthRateSinceOpening(late, 2.5e-3), 3.0 / 1.5e-3);
  // Open from the first sample: the whole span.
  const TimeSeries early{{0.0, 1e-3, 2e-3}, {0.5, 1.5, 2.5}};
  EXPECT_DOUBLE_EQ(growthRateSinceOpening(early, 2e-3), 2.5 / 2e-3);
  // Not open by t: no growth.
  EXPECT_DOUBLE_EQ(growthRateSinceOpening(late, 1.5e-3), 0.0);
  EXPECT_TRUE(std::isnan(growthRateSinceOpening(TimeSeries{}, 1e-3)));
}

}  // namespace
}  // namespace undex::app
