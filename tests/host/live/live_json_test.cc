// The MQTT payloads carry poses.csv's and events.csv's columns under the same names.
#include "host/live/live_json.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "host/io/csv.h"

namespace gazeflow {
namespace {

TEST(LiveJson, PoseMessageHasEveryPosesCsvColumn) {
  PoseRow r;
  r.frame = 12;
  r.time_s = 0.4;
  r.success = true;
  r.confidence = 0.9;
  r.yaw_deg = -12.5, r.pitch_deg = 3, r.roll_deg = 0.25;
  r.tx_mm = 1, r.ty_mm = 2, r.tz_mm = 750;
  r.n_features = 60, r.n_inliers = 41;
  r.reproj_px = 0.7;
  r.zone = "mirror_left";
  r.gaze_source = "eyes";
  const auto j = nlohmann::json::parse(pose_json("cab1", r, true, 1.5e12, 42.0));
  for (const auto& name : csv::split(std::string(kPosesHeader) + "," + kPosesExtraHeader))
    EXPECT_TRUE(j.contains(name)) << name;
  EXPECT_EQ(j["rig"], "cab1");
  EXPECT_EQ(j["frame"], 12);
  EXPECT_EQ(j["success"], 1);
  EXPECT_DOUBLE_EQ(j["yaw_deg"].get<double>(), -12.5);
  EXPECT_EQ(j["zone"], "mirror_left");
  EXPECT_TRUE(j["gaze_dx"].is_null());  // no gaze: empty in the CSV, null here
  EXPECT_EQ(j["processed"], 1);
  EXPECT_DOUBLE_EQ(j["latency_ms"].get<double>(), 42.0);

  PoseRow gap;
  gap.frame = 13;
  const auto g = nlohmann::json::parse(pose_json("cab1", gap, false, std::nullopt, std::nullopt));
  EXPECT_EQ(g["success"], 0);
  EXPECT_TRUE(g["yaw_deg"].is_null());
  EXPECT_EQ(g["processed"], 0);
  EXPECT_FALSE(g.contains("latency_ms"));
}

TEST(LiveJson, EventAndStatusMessages) {
  Event e;
  e.start_frame = 86, e.start_s = 2.866667, e.end_frame = 88, e.end_s = 2.966667;
  e.kind = event_kind::kOffRoadGlance;
  e.zone = "dashboard";
  e.value = 0.1;
  const auto j = nlohmann::json::parse(event_json("cab1", e));
  EXPECT_EQ(j["kind"], "off_road_glance");
  EXPECT_EQ(j["zone"], "dashboard");
  EXPECT_EQ(j["start_frame"], 86);
  EXPECT_NEAR(j["value"].get<double>(), 0.1, 1e-9);

  RigStatus s;
  s.rig = "cab1";
  s.state = "stalled";
  s.dropped = 5;
  s.latency.p99_ms = 80;
  s.mqtt_denied = 3;
  s.error = "";
  const auto st = nlohmann::json::parse(status_json(s));
  EXPECT_EQ(st["state"], "stalled");
  EXPECT_EQ(st["dropped"], 5);
  EXPECT_EQ(st["latency"]["p99_ms"], 80);
  EXPECT_EQ(st["mqtt_denied"], 3);
  EXPECT_FALSE(st.contains("error"));
}

}  // namespace
}  // namespace gazeflow
