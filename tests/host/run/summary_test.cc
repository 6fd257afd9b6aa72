// summary.json: keys docs/formats.md and the run command promise, NaN as null, error only when set.
#include "host/run/summary.h"

#include <gtest/gtest.h>

#include "host/io/json.h"

namespace gazeflow {
namespace {

TEST(Summary, KeysAndValues) {
  RunSummary s;
  s.session = "sessions/a";
  s.init_frame = 3;
  s.frames = 40;
  s.frames_with_pose = 35;
  s.success_rate_after_init = 35.0 / 37.0;
  s.models_built = 1;
  s.losses = 2;
  s.reacquired = 1;
  s.backend = "cpu";
  s.device = "host CPU";
  s.pose_solver = "lm";
  s.seed = 4000000000u;
  s.in_flight = 4;
  s.wall_s = 2.0;
  s.fps = 20.0;
  json::Value v;
  ASSERT_TRUE(json::parse(summary_json(s), &v).ok());
  auto num = [&](const char* k) {
    const json::Value* x = v.find(k);
    EXPECT_TRUE(x && x->is_number()) << k;
    return x && x->is_number() ? x->number : -1e300;
  };
  EXPECT_EQ(num("init_frame"), 3);
  EXPECT_EQ(num("frames"), 40);
  EXPECT_EQ(num("frames_with_pose"), 35);
  EXPECT_NEAR(num("success_rate_after_init"), 35.0 / 37.0, 1e-9);
  EXPECT_EQ(num("models_built"), 1);
  EXPECT_EQ(num("losses"), 2);
  EXPECT_EQ(num("reacquired"), 1);
  EXPECT_EQ(num("seed"), 4000000000.0);
  EXPECT_EQ(num("in_flight"), 4);
  EXPECT_EQ(num("wall_s"), 2.0);
  EXPECT_EQ(num("fps"), 20.0);
  EXPECT_EQ(v.find("backend")->string, "cpu");
  EXPECT_EQ(v.find("device")->string, "host CPU");
  EXPECT_EQ(v.find("pose_solver")->string, "lm");
  EXPECT_EQ(v.find("session")->string, "sessions/a");
  EXPECT_EQ(v.find("error"), nullptr);
}

TEST(Summary, NoFaceAndError) {
  RunSummary s;
  s.error = "s/right/000007.png: unreadable image";
  json::Value v;
  ASSERT_TRUE(json::parse(summary_json(s), &v).ok());
  EXPECT_EQ(v.find("init_frame")->number, -1);
  EXPECT_TRUE(v.find("success_rate_after_init")->is_null());
  ASSERT_NE(v.find("error"), nullptr);
  EXPECT_EQ(v.find("error")->string, s.error);
}

}  // namespace
}  // namespace gazeflow
