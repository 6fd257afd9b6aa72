// Per-task statistics: PRC, eyes-off-road time and per-zone glances clipped to the task's
// frames, reaction time to the first dwell frame (not the transition) or NaN when never,
// and the session's per-zone statistics, also mid-session.
#include <gtest/gtest.h>

#include "tests/engine/analytics/sequence.h"

namespace gazeflow {
namespace {

using testing::MonitorRun;
using testing::ZoneSequence;
using testing::find_zone;
using testing::run_monitor;

// 10 fps: road 0-4.9 s, mirror 5.0-6.9 s, road 7.0-9.9 s, "" 10.0-10.2 s (transition),
// radio 10.3-11.2 s, road 11.3-14.2 s.
ZoneSequence drive() {
  ZoneSequence seq(10);
  seq.zone("road_center", 50).zone("mirror_left", 20).zone("road_center", 30).none(3);
  seq.zone("radio", 10).zone("road_center", 30);
  return seq;
}

std::vector<TaskInterval> tasks() {
  return {{"look", 4.0, 8.0, ""},
          {"radio_task", 9.5, 12.0, "radio"},
          {"obstacle", 3.0, NAN, "mirror_left"},
          {"prompt", 9.5, NAN, "radio"},
          {"never", 12.0, NAN, "radio"}};
}

TEST(TaskStatistics, IntervalStatisticsAreClippedToTheTaskFrames) {
  const MonitorRun run = run_monitor(drive(), {}, tasks());
  ASSERT_EQ(run.stats.tasks.size(), 5u);
  const TaskStats& look = run.stats.tasks[0];
  EXPECT_EQ(look.label, "look");
  EXPECT_EQ(look.frames, 40);  // frames 40..79
  EXPECT_EQ(look.valid_frames, 40);
  EXPECT_NEAR(look.prc, 0.5, 1e-12);
  EXPECT_NEAR(look.eyes_off_road_s, 2.0, 1e-9);
  ASSERT_EQ(look.zones.size(), 2u);
  const ZoneStats* road = find_zone(look.zones, "road_center");
  const ZoneStats* mirror = find_zone(look.zones, "mirror_left");
  ASSERT_TRUE(road && mirror);
  EXPECT_EQ(road->glances, 2);  // the end of one and the start of the next
  EXPECT_NEAR(road->glance_total_s, 2.0, 1e-9);
  EXPECT_NEAR(road->glance_max_s, 1.0, 1e-9);
  EXPECT_EQ(mirror->glances, 1);
  EXPECT_NEAR(mirror->dwell_s, 2.0, 1e-9);
  EXPECT_NEAR(mirror->glance_frequency_per_min, 15.0, 1e-9);  // 1 glance in 4 valid s
  EXPECT_TRUE(std::isnan(look.reaction_s));
  EXPECT_EQ(look.reaction_zone, "");

  const TaskStats& radio = run.stats.tasks[1];
  EXPECT_EQ(radio.frames, 25);  // frames 95..119
  EXPECT_NEAR(radio.prc, 12 / 25.0, 1e-12);
  EXPECT_NEAR(radio.eyes_off_road_s, 1.3, 1e-9);  // transition included
  const ZoneStats* r = find_zone(radio.zones, "radio");
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->dwell_s, 1.0, 1e-9);
  EXPECT_NEAR(r->glance_total_s, 1.3, 1e-9);
  EXPECT_NEAR(radio.reaction_s, 0.8, 1e-9);
}

// A start between frames: the task holds frames 41..79, so the road glance before the
// mirror contributes its 9 frames in the task (0.9 s), not 0.95 s of nominal time.
TEST(TaskStatistics, BoundariesBetweenFramesSnapToTheFrames) {
  const MonitorRun run = run_monitor(drive(), {}, {{"late", 4.05, 8.0, ""}});
  const TaskStats& t = run.stats.tasks[0];
  EXPECT_EQ(t.frames, 39);
  const ZoneStats* road = find_zone(t.zones, "road_center");
  ASSERT_TRUE(road);
  EXPECT_NEAR(road->glance_total_s, 1.9, 1e-9);
  EXPECT_NEAR(road->dwell_s, 1.9, 1e-9);
  EXPECT_NEAR(t.eyes_off_road_s, 2.0, 1e-9);
}

TEST(TaskStatistics, ReactionTimeToTheFirstDwellFrameOrNever) {
  const MonitorRun run = run_monitor(drive(), {}, tasks());
  const TaskStats& obstacle = run.stats.tasks[2];
  EXPECT_NEAR(obstacle.reaction_s, 2.0, 1e-9);
  EXPECT_EQ(obstacle.reaction_zone, "mirror_left");
  EXPECT_EQ(obstacle.frames, 0);  // instantaneous: no interval statistics
  EXPECT_TRUE(std::isnan(obstacle.prc));
  EXPECT_TRUE(std::isnan(obstacle.eyes_off_road_s));
  EXPECT_TRUE(obstacle.zones.empty());
  // The radio transition starts at 10.0 s, its dwell at 10.3 s.
  EXPECT_NEAR(run.stats.tasks[3].reaction_s, 0.8, 1e-9);
  // The only radio glance starts before 12 s.
  EXPECT_TRUE(std::isnan(run.stats.tasks[4].reaction_s));
}

TEST(TaskStatistics, SessionZoneStatistics) {
  const MonitorRun run = run_monitor(drive());
  const SessionStatistics& st = run.stats;
  EXPECT_EQ(st.frames, 143);
  EXPECT_NEAR(st.duration_s, 14.3, 1e-9);
  EXPECT_NEAR(st.prc, 110 / 143.0, 1e-12);
  EXPECT_NEAR(st.eyes_off_road_s, 3.3, 1e-9);
  ASSERT_EQ(st.zones.size(), 3u);
  EXPECT_EQ(st.zones[0].zone, "mirror_left");  // by name
  EXPECT_EQ(st.zones[1].zone, "radio");
  EXPECT_EQ(st.zones[2].zone, "road_center");
  EXPECT_EQ(st.zones[2].glances, 3);
  EXPECT_NEAR(st.zones[2].dwell_s, 11.0, 1e-9);
  EXPECT_NEAR(st.zones[2].glance_total_s, 11.0, 1e-9);
  EXPECT_NEAR(st.zones[2].glance_max_s, 5.0, 1e-9);
  EXPECT_NEAR(st.zones[2].glance_mean_s, 11.0 / 3, 1e-9);
  EXPECT_NEAR(st.zones[2].glance_frequency_per_min, 3 / (14.3 / 60), 1e-9);
  EXPECT_NEAR(st.zones[1].dwell_s, 1.0, 1e-9);
  EXPECT_NEAR(st.zones[1].glance_total_s, 1.3, 1e-9);
}

TEST(TaskStatistics, MidSessionStatisticsCountTheOpenGlance) {
  std::unique_ptr<DistractionMonitor> m;
  ASSERT_TRUE(DistractionMonitor::Create({}, {}, &m).ok());
  ZoneSequence seq(30);
  seq.zone("road_center", 30).zone("radio", 20);
  for (const GazeSample& s : seq.samples()) ASSERT_TRUE(m->add(s, nullptr, nullptr).ok());
  const SessionStatistics st = m->statistics();
  EXPECT_NEAR(st.eyes_off_road_s, 20 / 30.0, 1e-9);
  const ZoneStats* radio = find_zone(st.zones, "radio");
  ASSERT_TRUE(radio);
  EXPECT_EQ(radio->glances, 1);
  EXPECT_TRUE(st.event_counts.empty());
}

}  // namespace
}  // namespace gazeflow
