// The monitor's contract: sample order checked, finish() once, completed events counted,
// analyse_offline equal to the live run, and the frame period robust to a dropped frame.
#include "engine/analytics/distraction_monitor.h"

#include <gtest/gtest.h>

#include "engine/analytics/analyse_offline.h"
#include "tests/engine/analytics/sequence.h"

namespace gazeflow {
namespace {

using testing::MonitorRun;
using testing::ZoneSequence;
using testing::run_monitor;

GazeSample sample(int frame, double t, const std::string& zone) {
  GazeSample s;
  s.frame = frame, s.time_s = t, s.valid = true, s.zone = zone;
  return s;
}

TEST(DistractionMonitor, CreateChecksOptionsAndTasks) {
  std::unique_ptr<DistractionMonitor> m;
  AnalyticsOptions bad;
  bad.glance_gap_s = -1;
  EXPECT_FALSE(DistractionMonitor::Create(bad, {}, &m).ok());
  EXPECT_FALSE(DistractionMonitor::Create({}, {{"t", 5, 1, ""}}, &m).ok());
  EXPECT_EQ(m, nullptr);
  EXPECT_TRUE(DistractionMonitor::Create({}, {{"t", 1, 5, ""}}, &m).ok());
  EXPECT_NE(m, nullptr);
}

TEST(DistractionMonitor, RejectsSamplesOutOfOrderAndAfterFinish) {
  std::unique_ptr<DistractionMonitor> m;
  ASSERT_TRUE(DistractionMonitor::Create({}, {}, &m).ok());
  ASSERT_TRUE(m->add(sample(0, 0.0, "road_center"), nullptr, nullptr).ok());
  ASSERT_TRUE(m->add(sample(1, 0.1, "road_center"), nullptr, nullptr).ok());
  EXPECT_FALSE(m->add(sample(2, 0.1, "road_center"), nullptr, nullptr).ok());  // same time
  EXPECT_FALSE(m->add(sample(1, 0.2, "road_center"), nullptr, nullptr).ok());  // same frame
  EXPECT_FALSE(m->add(sample(2, NAN, "road_center"), nullptr, nullptr).ok());
  EXPECT_EQ(m->statistics().frames, 2);  // the rejected samples changed nothing
  m->finish(nullptr);
  EXPECT_FALSE(m->add(sample(2, 0.2, "road_center"), nullptr, nullptr).ok());
}

TEST(DistractionMonitor, FinishTwiceReportsOnce) {
  std::unique_ptr<DistractionMonitor> m;
  ASSERT_TRUE(DistractionMonitor::Create({}, {}, &m).ok());
  ZoneSequence seq(10);
  seq.zone("radio", 25);
  for (const GazeSample& s : seq.samples()) ASSERT_TRUE(m->add(s, nullptr, nullptr).ok());
  std::vector<Event> first, second;
  m->finish(&first);
  m->finish(&second);
  EXPECT_EQ(first.size(), 1u);  // off_road_glance of 2.5 s
  EXPECT_TRUE(second.empty());
  EXPECT_EQ(m->statistics().event_counts.at(event_kind::kOffRoadGlance), 1);
}

TEST(DistractionMonitor, EventsOfOneSampleComeInTheDocumentedOrder) {
  // Frame 130 closes an eye closure and (by returning to the road) a 4 s radio glance.
  ZoneSequence seq(30);
  seq.zone("road_center", 10).zone("radio", 90).zone("radio", 30, 0.1).zone("road_center", 5);
  const MonitorRun run = run_monitor(seq);
  std::vector<std::string> kinds;
  for (const testing::Reported& r : run.completed)
    if (r.at_frame == 130) kinds.push_back(r.event.kind);
  EXPECT_EQ(kinds, (std::vector<std::string>{event_kind::kBlink, event_kind::kEyesClosed,
                                             event_kind::kOffRoadGlance,
                                             event_kind::kLongDistraction}));
}

TEST(AnalyseOffline, MatchesTheLiveRun) {
  ZoneSequence seq(30);
  seq.zone("road_center", 30).zone("mirror_left", 45).none(3).zone("radio", 70);
  seq.zone("road_center", 30, 0.1).zone("road_center", 20);
  const MonitorRun live = run_monitor(seq);
  std::vector<Event> events;
  SessionStatistics st;
  ASSERT_TRUE(analyse_offline(seq.samples(), {}, {}, &events, &st).ok());
  ASSERT_EQ(events.size(), live.completed.size());
  ASSERT_EQ(events.size(), 4u);  // off_road_glance, long_distraction, blink, eyes_closed
  for (size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(events[i].kind, live.completed[i].event.kind);
    EXPECT_EQ(events[i].start_frame, live.completed[i].event.start_frame);
    EXPECT_EQ(events[i].end_frame, live.completed[i].event.end_frame);
  }
  EXPECT_EQ(st.frames, seq.size());
  EXPECT_NEAR(st.eyes_off_road_s, live.stats.eyes_off_road_s, 1e-12);
}

TEST(AnalyseOffline, FailsOnBadOptionsOrSamples) {
  std::vector<Event> events;
  AnalyticsOptions bad;
  bad.prc_low = 0.5, bad.prc_high = 0.4;
  EXPECT_FALSE(analyse_offline({}, bad, {}, &events, nullptr).ok());
  const Status s =
      analyse_offline({sample(0, 1.0, "a"), sample(1, 0.5, "a")}, {}, {}, &events, nullptr);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("frame 1"), std::string::npos) << s.message();
}

TEST(FramePeriod, LowerMedianIgnoresADroppedFrame) {
  FramePeriod p;
  EXPECT_EQ(p.period_s(), 0);
  p.add(0.0);
  EXPECT_EQ(p.period_s(), 0);
  for (double t : {0.1, 0.2, 0.4, 0.5}) p.add(t);  // 0.3 dropped
  EXPECT_NEAR(p.period_s(), 0.1, 1e-12);
  p.add(0.8);  // two more dropped: differences 0.1 0.1 0.2 0.1 0.3
  EXPECT_NEAR(p.period_s(), 0.1, 1e-12);
}

TEST(FramePeriod, DurationsOfADroppedFrameSessionUseElapsedTime) {
  // 10 fps with frame 3 missing: the radio glance spans 0.0..0.5 s, 6 periods.
  std::unique_ptr<DistractionMonitor> m;
  ASSERT_TRUE(DistractionMonitor::Create({}, {}, &m).ok());
  for (int f : {0, 1, 2, 4, 5})
    ASSERT_TRUE(m->add(sample(f, f / 10.0, "radio"), nullptr, nullptr).ok());
  m->finish(nullptr);
  EXPECT_NEAR(m->statistics().eyes_off_road_s, 0.6, 1e-9);
  EXPECT_EQ(m->statistics().zones[0].glances, 1);
}

}  // namespace
}  // namespace gazeflow
