// Batch output folder names: basenames, trailing slashes, clashes.
#include "host/run/output_names.h"

#include <gtest/gtest.h>

namespace gazeflow {
namespace {

TEST(OutputNames, Basename) {
  EXPECT_EQ(session_basename("data/s1"), "s1");
  EXPECT_EQ(session_basename("data/s1/"), "s1");
  EXPECT_EQ(session_basename("data/s1//"), "s1");
  EXPECT_EQ(session_basename("s2"), "s2");
  EXPECT_EQ(session_basename("/"), "session");
  EXPECT_FALSE(session_basename(".").empty());
  EXPECT_NE(session_basename("."), ".");
}

TEST(OutputNames, ClashesGetSuffixes) {
  const auto names = unique_output_names({"a/s", "b/s", "c/t", "d/s/", "s-2"});
  ASSERT_EQ(names.size(), 5u);
  EXPECT_EQ(names[0], "s");
  EXPECT_EQ(names[1], "s-2");
  EXPECT_EQ(names[2], "t");
  EXPECT_EQ(names[3], "s-3");
  EXPECT_EQ(names[4], "s-2-2");  // its own name was taken by the second session
}

TEST(OutputNames, BookkeepingNamesAreNeverOutputNames) {
  // A session folder named like ROOT's own entries must not become them: `.partial` would
  // be swept with the runs in progress, `slurm` would replace the job files, `batch.json`
  // would block the batch's own record.
  const auto names = unique_output_names(
      {"in/.partial", "in/slurm", "in/batch.json", "in/sessions.csv", "in/report.html",
       "in/.hidden", "in/_slurm", "in/ok"});
  ASSERT_EQ(names.size(), 8u);
  EXPECT_EQ(names[0], "_.partial");
  EXPECT_EQ(names[1], "_slurm");
  EXPECT_EQ(names[2], "_batch.json");
  EXPECT_EQ(names[3], "_sessions.csv");
  EXPECT_EQ(names[4], "_report.html");
  EXPECT_EQ(names[5], "_.hidden");
  EXPECT_EQ(names[6], "_slurm-2");  // the mapped name was taken by the second session
  EXPECT_EQ(names[7], "ok");
  for (const auto& n : names) EXPECT_FALSE(is_reserved_output_name(n)) << n;
}

TEST(OutputNames, ReservedNames) {
  for (const auto& n : reserved_root_names()) EXPECT_TRUE(is_reserved_output_name(n)) << n;
  EXPECT_TRUE(is_reserved_output_name(".gazeflow-run"));
  EXPECT_FALSE(is_reserved_output_name("slurm-1"));
  EXPECT_FALSE(is_reserved_output_name("s1"));
}

}  // namespace
}  // namespace gazeflow
