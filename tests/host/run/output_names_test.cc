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

}  // namespace
}  // namespace gazeflow
