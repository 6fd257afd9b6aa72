// ValueHistogram: quantiles at its resolution, values outside the range at its ends,
// non-finite values ignored.
#include "engine/gaze/value_histogram.h"

#include <cmath>

#include <gtest/gtest.h>

namespace gazeflow {
namespace {

TEST(ValueHistogram, QuantilesOfWhatWasSeen) {
  ValueHistogram h(0, 3, 0.01);
  EXPECT_TRUE(std::isnan(h.quantile(0.5)));
  for (int i = 0; i < 100; ++i) h.add(i * 0.02);  // 0.00 .. 1.98
  EXPECT_EQ(h.total(), 100);
  EXPECT_NEAR(h.quantile(0.0), 0.0, 1e-9);
  EXPECT_NEAR(h.quantile(0.5), 0.98, 0.011);
  EXPECT_NEAR(h.quantile(0.9), 1.78, 0.011);
  EXPECT_NEAR(h.quantile(1.0), 1.98, 1e-9);
}

TEST(ValueHistogram, OutsideValuesCountAtTheEndsAndNonFiniteAreIgnored) {
  ValueHistogram h(-1, 1, 0.1);
  h.add(-5), h.add(5), h.add(NAN), h.add(INFINITY);
  EXPECT_EQ(h.total(), 2);
  EXPECT_NEAR(h.quantile(0), -1, 1e-9);
  EXPECT_NEAR(h.quantile(1), 1, 1e-9);
}

}  // namespace
}  // namespace gazeflow
