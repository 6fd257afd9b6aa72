// truth.csv: the closure columns appended after `occluded`, files written before them still
// read (closure = 1 - eye_open), the row format reading back.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "host/io/truth_csv.h"

namespace gazeflow {
namespace {

Status read(const std::string& text, std::vector<TruthRow>* rows) {
  std::istringstream in(text);
  return read_truth_csv(in, "truth.csv", rows);
}

TEST(TruthCsv, HeaderEndsWithTheClosureOfEachEye) {
  EXPECT_EQ(std::string(kTruthHeader), std::string(kTruthBaseHeader) + ",closure_right,closure_left");
  EXPECT_EQ(std::string(kTruthBaseHeader).rfind(",eye_open,zone,occluded"),
            std::string(kTruthBaseHeader).size() - 23);
}

TEST(TruthCsv, ReadsTheClosureColumns) {
  std::vector<TruthRow> rows;
  ASSERT_TRUE(read(std::string(kTruthHeader) + "\n"
                   "0,0,1,2,3,4,5,6,7,8,0.9,road_center,0,0.25,0.5\n"
                   "1,0.1,1,2,3,4,5,6,7,8,0.4,,1,,0.75\n",  // empty: 1 - eye_open
                   &rows)
                  .ok());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].closure_right, 0.25);
  EXPECT_EQ(rows[0].closure_left, 0.5);
  EXPECT_EQ(rows[0].closure(), 0.375);
  EXPECT_EQ(rows[0].zone, "road_center");
  EXPECT_NEAR(rows[1].closure_right, 0.6, 1e-12);
  EXPECT_EQ(rows[1].closure_left, 0.75);
  EXPECT_TRUE(rows[1].occluded);
}

TEST(TruthCsv, FilesWithoutTheClosureColumnsReadAsOneMinusEyeOpen) {
  std::vector<TruthRow> rows;
  ASSERT_TRUE(read(std::string(kTruthBaseHeader) + "\n0,0,0,0,0,0,0,750,0,0,0.8,,0\n", &rows).ok());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_NEAR(rows[0].closure_right, 0.2, 1e-12);
  EXPECT_NEAR(rows[0].closure_left, 0.2, 1e-12);
  // A full header but rows of the older length: the same.
  ASSERT_TRUE(read(std::string(kTruthHeader) + "\n0,0,0,0,0,0,0,750,0,0,0.3,,0\n", &rows).ok());
  EXPECT_NEAR(rows[0].closure(), 0.7, 1e-12);
  // Extra columns that are not the closure ones are ignored.
  ASSERT_TRUE(read(std::string(kTruthBaseHeader) + ",note,other\n0,0,0,0,0,0,0,750,0,0,1,,0,0.9,0.9\n",
                   &rows).ok());
  EXPECT_EQ(rows[0].closure_right, 0);
}

TEST(TruthCsv, BadClosureNamesTheLineAndColumn) {
  std::vector<TruthRow> rows;
  const Status s = read(std::string(kTruthHeader) + "\n0,0,0,0,0,0,0,750,0,0,1,,0,0,x\n", &rows);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "truth.csv:2: bad number in column 'closure_left'");
  EXPECT_FALSE(read(std::string(kTruthHeader) + "\n0,0,0,0,0,0,0,750,0,0,1,,0,nan,0\n", &rows).ok());
  const Status h = read("frame,time_s\n", &rows);
  ASSERT_FALSE(h.ok());
  EXPECT_EQ(h.message(), std::string("truth.csv: header must start with '") + kTruthBaseHeader + "'");
}

TEST(TruthCsv, RowsFormatWithTheClosureAndReadBack) {
  TruthRow r;
  r.frame = 3;
  r.time_s = 0.1;
  r.eye_open = 0.7;
  r.zone = "phone";
  EXPECT_EQ(format_truth_row(r), "3,0.1,0,0,0,0,0,0,0,0,0.7,phone,0,0.3,0.3");  // unset: 1 - eye_open
  r.closure_right = 0.1;
  r.closure_left = 0.9;
  r.occluded = true;
  const std::string line = format_truth_row(r);
  EXPECT_EQ(line, "3,0.1,0,0,0,0,0,0,0,0,0.7,phone,1,0.1,0.9");
  std::vector<TruthRow> rows;
  ASSERT_TRUE(read(std::string(kTruthHeader) + "\n" + line + "\n", &rows).ok());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(format_truth_row(rows[0]), line);
}

}  // namespace
}  // namespace gazeflow
