// GlanceTracker (ISO 15007-1 glances): transitions go to the next glance, short invalid or
// zone-less gaps inside a glance are bridged and long ones split it, and the session end
// closes an open glance at its last frame on the zone.
#include "engine/analytics/glance_tracker.h"

#include <gtest/gtest.h>

#include "tests/engine/analytics/sequence.h"

namespace gazeflow {
namespace {

using testing::ZoneSequence;

struct Tracked {
  std::vector<Glance> glances;
  std::vector<int> closed_at;  // frame of the sample that closed each glance, -1 = finish
};

Tracked track(const ZoneSequence& seq, bool finish = true) {
  GlanceTracker tracker(0.3);
  const double period = 1 / seq.fps();
  Tracked out;
  for (const GazeSample& s : seq.samples()) {
    tracker.add(s, period, &out.glances);
    out.closed_at.resize(out.glances.size(), s.frame);
  }
  if (finish) tracker.finish(period, &out.glances);
  out.closed_at.resize(out.glances.size(), -1);
  return out;
}

void expect_glance(const Glance& g, const std::string& zone, int first, int dwell, int last,
                   double fps) {
  EXPECT_EQ(g.zone, zone);
  EXPECT_EQ(g.first_frame, first) << zone;
  EXPECT_EQ(g.dwell_frame, dwell) << zone;
  EXPECT_EQ(g.last_frame, last) << zone;
  EXPECT_NEAR(g.start_s, first / fps, 1e-9) << zone;
  EXPECT_NEAR(g.dwell_start_s, dwell / fps, 1e-9) << zone;
  EXPECT_NEAR(g.end_s, (last + 1) / fps, 1e-9) << zone;
}

TEST(GlanceTracker, TransitionFramesBelongToTheNextGlance) {
  ZoneSequence seq(30);
  seq.zone("road_center", 30).none(6).zone("mirror_left", 30).none(3).zone("road_center", 30);
  const Tracked t = track(seq);
  ASSERT_EQ(t.glances.size(), 3u);
  expect_glance(t.glances[0], "road_center", 0, 0, 29, 30);
  expect_glance(t.glances[1], "mirror_left", 30, 36, 65, 30);
  expect_glance(t.glances[2], "road_center", 66, 69, 98, 30);
  EXPECT_NEAR(t.glances[1].duration_s(), 1.2, 1e-9);  // 6 transition + 30 dwell frames
  EXPECT_NEAR(t.glances[1].dwell_s(), 1.0, 1e-9);
  // Live: a glance closes at the first frame of the next zone.
  EXPECT_EQ(t.closed_at[0], 36);
  EXPECT_EQ(t.closed_at[1], 69);
  EXPECT_EQ(t.closed_at[2], -1);
}

TEST(GlanceTracker, AdjacentZonesWithoutTransition) {
  ZoneSequence seq(10);
  seq.zone("a", 3).zone("b", 3).zone("a", 1);
  const Tracked t = track(seq);
  ASSERT_EQ(t.glances.size(), 3u);
  expect_glance(t.glances[0], "a", 0, 0, 2, 10);
  expect_glance(t.glances[1], "b", 3, 3, 5, 10);
  expect_glance(t.glances[2], "a", 6, 6, 6, 10);
}

TEST(GlanceTracker, ShortInvalidOrZonelessGapIsBridged) {
  for (bool invalid : {true, false}) {
    ZoneSequence seq(30);
    seq.zone("mirror_left", 30);
    invalid ? seq.invalid(9) : seq.none(9);  // 0.3 s: at most glance_gap_s
    seq.zone("mirror_left", 30);
    const Tracked t = track(seq);
    ASSERT_EQ(t.glances.size(), 1u) << invalid;
    expect_glance(t.glances[0], "mirror_left", 0, 0, 68, 30);
    EXPECT_NEAR(t.glances[0].duration_s(), 2.3, 1e-9);  // the gap counts into the glance
  }
}

TEST(GlanceTracker, LongInvalidGapSplitsWithoutTransition) {
  ZoneSequence seq(30);
  seq.zone("mirror_left", 30).invalid(10).zone("mirror_left", 30);
  const Tracked t = track(seq);
  ASSERT_EQ(t.glances.size(), 2u);
  expect_glance(t.glances[0], "mirror_left", 0, 0, 29, 30);
  expect_glance(t.glances[1], "mirror_left", 40, 40, 69, 30);
  // Closed as soon as the gap exceeds 0.3 s: at its 10th frame.
  EXPECT_EQ(t.closed_at[0], 39);
}

TEST(GlanceTracker, LongZonelessGapSplitsAndIsTheNextTransition) {
  ZoneSequence seq(30);
  seq.zone("mirror_left", 30).none(10).zone("mirror_left", 30);
  const Tracked t = track(seq);
  ASSERT_EQ(t.glances.size(), 2u);
  expect_glance(t.glances[0], "mirror_left", 0, 0, 29, 30);
  expect_glance(t.glances[1], "mirror_left", 30, 40, 69, 30);
}

TEST(GlanceTracker, LongInvalidRunCutsTheTransition) {
  ZoneSequence seq(30);
  seq.zone("road_center", 30).none(5).invalid(10).none(2).zone("radio", 30);
  const Tracked t = track(seq);
  ASSERT_EQ(t.glances.size(), 2u);
  expect_glance(t.glances[0], "road_center", 0, 0, 29, 30);
  expect_glance(t.glances[1], "radio", 45, 47, 76, 30);  // only the "" after the cut
}

TEST(GlanceTracker, ShortInvalidRunInsideTheTransitionIsBridged) {
  ZoneSequence seq(30);
  seq.zone("road_center", 30).invalid(20).none(2).invalid(3).none(2).zone("radio", 30);
  const Tracked t = track(seq);
  ASSERT_EQ(t.glances.size(), 2u);
  expect_glance(t.glances[1], "radio", 50, 57, 86, 30);  // invalid frames 20..49 in no glance
}

TEST(GlanceTracker, SessionEndingMidGlanceClosesAtTheLastZoneFrame) {
  ZoneSequence seq(30);
  seq.zone("road_center", 30).zone("radio", 20);
  Tracked t = track(seq);
  ASSERT_EQ(t.glances.size(), 2u);
  expect_glance(t.glances[1], "radio", 30, 30, 49, 30);
  EXPECT_EQ(t.closed_at[1], -1);

  // Ending inside a bridgeable gap: the trailing frames belong to no glance.
  seq.none(5);
  t = track(seq);
  ASSERT_EQ(t.glances.size(), 2u);
  expect_glance(t.glances[1], "radio", 30, 30, 49, 30);

  // Without finish() the glance stays open.
  EXPECT_EQ(track(seq, false).glances.size(), 1u);
}

TEST(GlanceTracker, OpenGlanceReportsItsExtentSoFar) {
  GlanceTracker tracker(0.3);
  std::vector<Glance> closed;
  ZoneSequence seq(10);
  seq.none(2).zone("radio", 4).none(1);
  for (const GazeSample& s : seq.samples()) tracker.add(s, 0.1, &closed);
  EXPECT_TRUE(closed.empty());
  const std::optional<Glance> g = tracker.open(0.1);
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->first_frame, 0);
  EXPECT_EQ(g->last_frame, 5);
  EXPECT_NEAR(g->duration_s(), 0.6, 1e-9);
  EXPECT_NEAR(tracker.pending_transition_s(), 0.6, 1e-9);  // the "" at frame 6
}

TEST(GlanceTracker, HoleInFrameTimesCutsTheTransition) {
  GlanceTracker tracker(0.3);
  std::vector<Glance> closed;
  auto sample = [](int frame, double t, const std::string& zone) {
    GazeSample s;
    s.frame = frame, s.time_s = t, s.valid = true, s.zone = zone;
    return s;
  };
  tracker.add(sample(0, 0.0, ""), 0.1, &closed);
  tracker.add(sample(1, 0.1, ""), 0.1, &closed);
  tracker.add(sample(2, 1.0, "radio"), 0.1, &closed);  // 0.8 s of missing frames before it
  tracker.finish(0.1, &closed);
  ASSERT_EQ(closed.size(), 1u);
  EXPECT_EQ(closed[0].first_frame, 2);
}

}  // namespace
}  // namespace gazeflow
