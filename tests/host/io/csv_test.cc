// Strict numeric CSV fields (docs/guarantees.md "Strict input", docs/formats.md
// "Conventions"): only finite decimals are numbers.
#include "host/io/csv.h"

#include <gtest/gtest.h>

namespace gazeflow {
namespace {

TEST(CsvParse, FiniteNumbersOnly) {
  EXPECT_EQ(csv::parse("1.5"), 1.5);
  EXPECT_EQ(csv::parse("-2e3"), -2000.0);
  for (const char* bad : {"", "nan", "NaN", "inf", "-inf", "1e999", "-1e999", "1.5x", "abc"})
    EXPECT_FALSE(csv::parse(bad).has_value()) << bad;
}

}  // namespace
}  // namespace gazeflow
