// Eyes-off-road events of the monitor: the 2 s single glance (at and just below the
// threshold, transitions included), long distraction across off-road zones, visual time
// sharing from short glances; each onset comes at the crossing frame, before completion.
#include <gtest/gtest.h>

#include "tests/engine/analytics/sequence.h"

namespace gazeflow {
namespace {

using testing::Reported;
using testing::MonitorRun;
using testing::ZoneSequence;
using testing::run_monitor;

void expect_event(const Event& e, int start, int end, double fps, const std::string& zone,
                  double value) {
  EXPECT_EQ(e.start_frame, start) << e.kind;
  EXPECT_EQ(e.end_frame, end) << e.kind;
  EXPECT_NEAR(e.start_s, start / fps, 1e-9) << e.kind;
  EXPECT_NEAR(e.end_s, (end + 1) / fps, 1e-9) << e.kind;
  EXPECT_EQ(e.zone, zone) << e.kind;
  EXPECT_NEAR(e.value, value, 1e-9) << e.kind;
}

TEST(OffRoadGlance, ExactlyTwoSecondsIsAnEventWithOnsetAtItsLastFrame) {
  ZoneSequence seq(30);
  seq.zone("road_center", 30).zone("mirror_left", 60).zone("road_center", 30);
  const MonitorRun run = run_monitor(seq);
  const std::vector<Reported> done = run.completed_of(event_kind::kOffRoadGlance);
  ASSERT_EQ(done.size(), 1u);
  expect_event(done[0].event, 30, 89, 30, "mirror_left", 2.0);
  EXPECT_EQ(done[0].at_frame, 90);  // complete once the road glance starts
  const std::vector<Reported> on = run.onsets_of(event_kind::kOffRoadGlance);
  ASSERT_EQ(on.size(), 1u);
  EXPECT_EQ(on[0].at_frame, 89);  // the 60th frame: the threshold is met there
  EXPECT_EQ(on[0].event.start_frame, 30);
  EXPECT_EQ(on[0].event.end_frame, -1);
  EXPECT_NEAR(on[0].event.value, 2.0, 1e-9);
  EXPECT_EQ(on[0].event.zone, "mirror_left");
  EXPECT_EQ(run.stats.event_counts.at(event_kind::kOffRoadGlance), 1);
  EXPECT_NEAR(run.stats.eyes_off_road_s, 2.0, 1e-9);
}

TEST(OffRoadGlance, JustBelowTheThresholdIsNoEvent) {
  ZoneSequence seq(30);
  seq.zone("road_center", 30).zone("mirror_left", 59).zone("road_center", 30);
  const MonitorRun run = run_monitor(seq);
  EXPECT_TRUE(run.completed_of(event_kind::kOffRoadGlance).empty());
  EXPECT_TRUE(run.onsets_of(event_kind::kOffRoadGlance).empty());
  EXPECT_EQ(run.stats.event_counts.count(event_kind::kOffRoadGlance), 0u);
}

TEST(OffRoadGlance, TheTransitionCountsTowardsTheGlance) {
  ZoneSequence seq(30);
  seq.zone("road_center", 30).none(6).zone("radio", 54).zone("road_center", 30);
  const MonitorRun run = run_monitor(seq);
  const std::vector<Reported> done = run.completed_of(event_kind::kOffRoadGlance);
  ASSERT_EQ(done.size(), 1u);
  expect_event(done[0].event, 30, 89, 30, "radio", 2.0);
  ASSERT_EQ(run.onsets_of(event_kind::kOffRoadGlance).size(), 1u);
  EXPECT_EQ(run.onsets_of(event_kind::kOffRoadGlance)[0].at_frame, 89);
}

TEST(OffRoadGlance, RoadZonesAreNotOffRoad) {
  ZoneSequence seq(30);
  seq.zone("road_center", 30).zone("road_left", 90).zone("road_center", 30);
  const MonitorRun run = run_monitor(seq);
  EXPECT_TRUE(run.completed_of(event_kind::kOffRoadGlance).empty());
  EXPECT_TRUE(run.completed_of(event_kind::kLongDistraction).empty());
  EXPECT_NEAR(run.stats.eyes_off_road_s, 0, 1e-12);
}

TEST(OffRoadGlance, SessionEndingMidGlanceCompletesAtFinish) {
  ZoneSequence seq(30);
  seq.zone("road_center", 30).zone("radio", 90);
  const MonitorRun run = run_monitor(seq);
  const std::vector<Reported> g = run.completed_of(event_kind::kOffRoadGlance);
  const std::vector<Reported> d = run.completed_of(event_kind::kLongDistraction);
  ASSERT_EQ(g.size(), 1u);
  ASSERT_EQ(d.size(), 1u);
  expect_event(g[0].event, 30, 119, 30, "radio", 3.0);
  expect_event(d[0].event, 30, 119, 30, "", 3.0);
  EXPECT_EQ(g[0].at_frame, -1);
  EXPECT_EQ(d[0].at_frame, -1);
}

TEST(LongDistraction, SpansTwoOffRoadZones) {
  ZoneSequence seq(30);
  // 1.5 s + 0.1 s transition + 1.5 s: no single glance reaches 2 s, together 3.1 s.
  seq.zone("road_center", 30).zone("mirror_left", 45).none(3).zone("radio", 45);
  seq.zone("road_center", 30);
  const MonitorRun run = run_monitor(seq);
  EXPECT_TRUE(run.completed_of(event_kind::kOffRoadGlance).empty());
  const std::vector<Reported> done = run.completed_of(event_kind::kLongDistraction);
  ASSERT_EQ(done.size(), 1u);
  expect_event(done[0].event, 30, 122, 30, "", 93 / 30.0);
  EXPECT_EQ(done[0].at_frame, 123);
  const std::vector<Reported> on = run.onsets_of(event_kind::kLongDistraction);
  ASSERT_EQ(on.size(), 1u);
  EXPECT_EQ(on[0].at_frame, 119);  // 90 frames from frame 30
  EXPECT_EQ(on[0].event.start_frame, 30);
  EXPECT_NEAR(on[0].event.value, 3.0, 1e-9);
}

TEST(LongDistraction, ARoadGlanceInBetweenBreaksIt) {
  ZoneSequence seq(30);
  seq.zone("road_center", 30).zone("mirror_left", 45).zone("road_left", 3).zone("radio", 45);
  seq.zone("road_center", 30);
  const MonitorRun run = run_monitor(seq);
  EXPECT_TRUE(run.completed_of(event_kind::kLongDistraction).empty());
  EXPECT_TRUE(run.onsets_of(event_kind::kLongDistraction).empty());
}

TEST(LongDistraction, UnknownTimeLongerThanTheGapBreaksIt) {
  ZoneSequence seq(30);
  seq.zone("road_center", 30).zone("mirror_left", 45).invalid(10).zone("radio", 45);
  seq.zone("road_center", 30);
  EXPECT_TRUE(run_monitor(seq).completed_of(event_kind::kLongDistraction).empty());
}

TEST(LongDistraction, CompletesAsSoonAsTheGapRulesOutAContinuation) {
  ZoneSequence seq(30);
  seq.zone("road_center", 30).zone("radio", 100).invalid(20).zone("road_center", 30);
  const MonitorRun run = run_monitor(seq);
  const std::vector<Reported> done = run.completed_of(event_kind::kLongDistraction);
  ASSERT_EQ(done.size(), 1u);
  expect_event(done[0].event, 30, 129, 30, "", 100 / 30.0);
  EXPECT_EQ(done[0].at_frame, 139);  // the 10th invalid frame: > 0.3 s without a glance
}

// 10 fps: ten cycles of 1.5 s road + 1.5 s mirror, then 40 s of road. The trailing 30 s
// window reaches 10 s off road at the 100th mirror frame (the 7th glance's 10th frame,
// frame 195 + 9), peaks at 15 s (frame 299) and last holds 10 s at frame 409, when
// the window [11.0 s, 41.0 s) still holds 1.0 s of the 4th glance and 6 whole glances.
TEST(VisualTimeSharing, FromSeveralShortOffRoadGlances) {
  ZoneSequence seq(10);
  for (int k = 0; k < 10; ++k) seq.zone("road_center", 15).zone("mirror_left", 15);
  seq.zone("road_center", 400);
  const MonitorRun run = run_monitor(seq);
  EXPECT_TRUE(run.completed_of(event_kind::kOffRoadGlance).empty());
  EXPECT_TRUE(run.completed_of(event_kind::kLongDistraction).empty());
  const std::vector<Reported> done = run.completed_of(event_kind::kVisualTimeSharing);
  ASSERT_EQ(done.size(), 1u);
  expect_event(done[0].event, 204, 409, 10, "", 15.0);
  EXPECT_EQ(done[0].at_frame, 410);
  const std::vector<Reported> on = run.onsets_of(event_kind::kVisualTimeSharing);
  ASSERT_EQ(on.size(), 1u);
  EXPECT_EQ(on[0].at_frame, 204);
  EXPECT_EQ(on[0].event.start_frame, 204);
  EXPECT_NEAR(on[0].event.value, 10.0, 1e-9);
  EXPECT_NEAR(run.stats.eyes_off_road_s, 15.0, 1e-9);
}

TEST(VisualTimeSharing, NineSecondsInTheWindowIsNoEvent) {
  ZoneSequence seq(10);
  for (int k = 0; k < 6; ++k) seq.zone("road_center", 15).zone("mirror_left", 15);
  seq.zone("road_center", 400);
  const MonitorRun run = run_monitor(seq);
  EXPECT_TRUE(run.completed_of(event_kind::kVisualTimeSharing).empty());
  EXPECT_TRUE(run.onsets_of(event_kind::kVisualTimeSharing).empty());
}

}  // namespace
}  // namespace gazeflow
