// Fatigue events on hand-written sequences: microsleep and sleep (with their onsets, at the
// end of a session, across short unknown gaps), nods against looks down, unresponsiveness
// (stillness with noise, escalation, the face lost after a drop) and the driver state.
#include <random>

#include <gtest/gtest.h>

#include "tests/engine/analytics/fatigue_sequence.h"

namespace gazeflow {
namespace {

using testing::FatigueRun;
using testing::FatigueSequence;
using testing::Look;
using testing::Reported;
using testing::run_fatigue;

TEST(Microsleep, OneAndAHalfSecondsIsOneMicrosleepWithItsOnset) {
  FatigueSequence seq(30);
  seq.open(30).closed(45).open(30);  // frames 30..74
  const FatigueRun run = run_fatigue(seq);
  const std::vector<Reported> ms = run.completed_of(event_kind::kMicrosleep);
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_EQ(ms[0].event.start_frame, 30);
  EXPECT_EQ(ms[0].event.end_frame, 74);
  EXPECT_NEAR(ms[0].event.value, 1.5, 1e-9);
  EXPECT_EQ(ms[0].at_frame, 75);
  const std::vector<Reported> on = run.onsets_of(event_kind::kMicrosleep);
  ASSERT_EQ(on.size(), 1u);
  EXPECT_EQ(on[0].at_frame, 59);  // the 30th closed frame
  EXPECT_EQ(on[0].event.start_frame, 30);
  EXPECT_NEAR(on[0].event.value, 1.0, 1e-9);
  EXPECT_TRUE(run.completed_of(event_kind::kSleep).empty());
  EXPECT_TRUE(run.onsets_of(event_kind::kSleep).empty());
  EXPECT_EQ(run.stats.fatigue.microsleeps, 1);
  EXPECT_EQ(run.stats.fatigue.blinks.count, 0);  // never both
  EXPECT_EQ(run.stats.event_counts.at(event_kind::kMicrosleep), 1);
  ASSERT_EQ(run.stats.fatigue.episodes.size(), 1u);
  EXPECT_EQ(run.stats.fatigue.episodes[0].kind, event_kind::kMicrosleep);
}

TEST(Microsleep, ThreeAndAHalfSecondsIsOneSleepAndNoMicrosleep) {
  FatigueSequence seq(30);
  seq.open(30).closed(105).open(30);  // frames 30..134
  const FatigueRun run = run_fatigue(seq);
  const std::vector<Reported> sleep = run.completed_of(event_kind::kSleep);
  ASSERT_EQ(sleep.size(), 1u);
  EXPECT_EQ(sleep[0].event.start_frame, 30);
  EXPECT_EQ(sleep[0].event.end_frame, 134);
  EXPECT_NEAR(sleep[0].event.value, 3.5, 1e-9);
  EXPECT_TRUE(run.completed_of(event_kind::kMicrosleep).empty());
  // Both onsets, as the thresholds are crossed.
  ASSERT_EQ(run.onsets_of(event_kind::kMicrosleep).size(), 1u);
  const std::vector<Reported> on = run.onsets_of(event_kind::kSleep);
  ASSERT_EQ(on.size(), 1u);
  EXPECT_EQ(on[0].at_frame, 119);  // the 90th closed frame
  EXPECT_NEAR(on[0].event.value, 3.0, 1e-9);
  EXPECT_EQ(run.stats.fatigue.sleeps, 1);
  EXPECT_EQ(run.stats.fatigue.microsleeps, 0);
}

TEST(Microsleep, ASessionEndingMidClosureClosesItsEpisodeAtFinish) {
  FatigueSequence seq(30);
  seq.open(30).closed(60);  // frames 30..89, still closed at the end
  const FatigueRun run = run_fatigue(seq);
  const std::vector<Reported> ms = run.completed_of(event_kind::kMicrosleep);
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_EQ(ms[0].at_frame, -1);
  EXPECT_EQ(ms[0].event.end_frame, 89);
  EXPECT_NEAR(ms[0].event.end_s, 3.0, 1e-9);
  EXPECT_NEAR(ms[0].event.value, 2.0, 1e-9);
  EXPECT_NEAR(run.stats.fatigue.closed_max_s, 2.0, 1e-9);
}

TEST(Microsleep, ShortUnknownGapsAreBridgedLongerOnesEndTheEpisode) {
  // One eye hidden for 6 frames (0.2 s = closure_gap_s) inside 1.5 s: one microsleep.
  FatigueSequence bridged(30);
  bridged.open(30).closed(20).closed(6, NAN).closed(19).open(30);
  FatigueRun run = run_fatigue(bridged);
  std::vector<Reported> ms = run.completed_of(event_kind::kMicrosleep);
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_EQ(ms[0].event.start_frame, 30);
  EXPECT_EQ(ms[0].event.end_frame, 74);
  EXPECT_NEAR(ms[0].event.value, 1.5, 1e-9);
  EXPECT_EQ(run.stats.fatigue.blinks.count, 0);

  // 7 unknown frames: the episode ends at its last closed frame, at the 7th unknown frame.
  FatigueSequence cut(30);
  cut.open(30).closed(20).closed(7, NAN).closed(19).open(30);
  run = run_fatigue(cut);
  EXPECT_TRUE(run.completed_of(event_kind::kMicrosleep).empty());
  EXPECT_TRUE(run.onsets_of(event_kind::kMicrosleep).empty());
  EXPECT_EQ(run.stats.fatigue.blinks.count, 2);
  EXPECT_NEAR(run.stats.fatigue.closed_max_s, 20 / 30.0, 1e-9);
  EXPECT_EQ(run.stats.fatigue.closure_known_frames, run.stats.fatigue.frames - 7);
}

// 3 s eyes open at pitch 0 (the baseline), then the head drops to 15 deg over 10 frames,
// stays 20 frames, comes back over 10 frames, with the eyes closed or open meanwhile.
FatigueSequence head_drop(double closure) {
  FatigueSequence seq(30);
  seq.open(90);
  Look l;
  l.closure = closure;
  for (int i = 1; i <= 10; ++i) l.head_pitch = 1.5 * i, seq.add(l);  // frames 90..99
  seq.frames(20, l);                                                   // 100..119
  for (int i = 9; i >= 0; --i) l.head_pitch = 1.5 * i, seq.add(l);   // 120..129
  seq.open(60);
  return seq;
}

TEST(Microsleep, AShortDipThatStaysHalfClosedIsBridgedAReopeningIsNot) {
  // A 1.5 s closure with three frames read at 0.55 in its middle (a noisy measurement while
  // the head nods): one microsleep over the whole closure.
  FatigueSequence dip(30);
  dip.open(30).closed(20).closed(3, 0.55).closed(22).open(30);  // frames 30..74
  const FatigueRun a = run_fatigue(dip);
  const std::vector<Reported> ms = a.completed_of(event_kind::kMicrosleep);
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_EQ(ms[0].event.start_frame, 30);
  EXPECT_EQ(ms[0].event.end_frame, 74);
  EXPECT_EQ(a.stats.fatigue.blinks.count, 0);
  // The same three frames near open (0.1): the lids opened, two blinks and no microsleep.
  FatigueSequence reopen(30);
  reopen.open(30).closed(20).closed(3, 0.1).closed(22).open(30);
  const FatigueRun b = run_fatigue(reopen);
  EXPECT_TRUE(b.completed_of(event_kind::kMicrosleep).empty());
  EXPECT_EQ(b.stats.fatigue.blinks.count, 2);
  // A half-closed spell longer than closure_gap_s ends the episode too.
  FatigueSequence squint(30);
  squint.open(30).closed(20).closed(10, 0.55).closed(22).open(30);
  EXPECT_TRUE(run_fatigue(squint).completed_of(event_kind::kMicrosleep).empty());
}

TEST(Nod, AHeadDropWithClosedEyesThatComesBackIsANod) {
  const FatigueRun run = run_fatigue(head_drop(1.0));
  const std::vector<Reported> nods = run.completed_of(event_kind::kNod);
  ASSERT_EQ(nods.size(), 1u);
  EXPECT_EQ(nods[0].event.start_frame, 93);  // 6 deg: half the 10 deg drop
  EXPECT_EQ(nods[0].event.end_frame, 124);   // back at 7.5 deg, half of 15
  EXPECT_EQ(nods[0].at_frame, 124);
  EXPECT_NEAR(nods[0].event.value, 15, 1e-9);
  EXPECT_EQ(run.stats.fatigue.nods, 1);
  // 40 closed frames: also a microsleep, listed with the head's drop.
  ASSERT_EQ(run.completed_of(event_kind::kMicrosleep).size(), 1u);
  bool listed = false;
  for (const FatigueEpisode& e : run.stats.fatigue.episodes)
    if (e.kind == event_kind::kMicrosleep) {
      listed = true;
      EXPECT_NEAR(e.head_drop_deg, 13.5, 1e-9);  // from 1.5 deg at its first closed frame
    }
  EXPECT_TRUE(listed);
}

TEST(Nod, LookingDownWithOpenEyesIsNoNod) {
  const FatigueRun run = run_fatigue(head_drop(0.0));
  EXPECT_TRUE(run.completed_of(event_kind::kNod).empty());
  EXPECT_EQ(run.stats.fatigue.nods, 0);
  // A blink while looking down is no nod either.
  FatigueSequence seq(30);
  seq.open(90);
  Look down;
  down.head_pitch = 15;
  seq.open(20, down).closed(4, 1.0, down).open(20, down).open(30);
  EXPECT_TRUE(run_fatigue(seq).completed_of(event_kind::kNod).empty());
}

// Square-wave head and eye movement (+-10 deg every 15 frames) for `moving` frames, then
// still at 0 with noise (head +-0.1, eyes +-1.5 deg, uniform, seeded), then moving again.
FatigueSequence still_period(int moving, int still, double eye_noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> head(-0.1, 0.1), eye(-eye_noise, eye_noise);
  FatigueSequence seq(30);
  seq.sway(0);
  auto move = [&](int n) {
    for (int i = 0; i < n; ++i) {
      Look l;
      const double a = (i / 15) % 2 == 0 ? 10 : -10;
      l.head_yaw = a, l.eye_yaw = a, l.eye_pitch = -a;
      seq.add(l);
    }
  };
  move(moving);
  for (int i = 0; i < still; ++i) {
    Look l;
    l.head_yaw = head(rng), l.head_pitch = head(rng);
    l.eye_yaw = eye(rng), l.eye_pitch = eye(rng);
    seq.add(l);
  }
  move(60);
  return seq;
}

TEST(Unresponsive, ThreeSecondsOfStillnessWithEscalatingOnsets) {
  // Moving frames 0..59 (the last 15 at -10), still 60..389, moving from 390.
  const FatigueRun run = run_fatigue(still_period(60, 330, 1.5, 7));
  // The 0.2 s average still holds a moving frame up to frame 64: the still window starts at
  // 65 and spans 3 s at frame 154.
  const std::vector<Reported> on = run.onsets_of(event_kind::kUnresponsive);
  ASSERT_EQ(on.size(), 3u);
  EXPECT_EQ(on[0].at_frame, 154);
  EXPECT_EQ(on[0].event.start_frame, 65);
  EXPECT_NEAR(on[0].event.value, 3.0, 1e-9);
  EXPECT_EQ(on[1].at_frame, 244);  // 6 s
  EXPECT_EQ(on[1].event.start_frame, 65);
  EXPECT_NEAR(on[1].event.value, 6.0, 1e-9);
  EXPECT_EQ(on[2].at_frame, 334);  // 9 s
  EXPECT_NEAR(on[2].event.value, 9.0, 1e-9);
  const std::vector<Reported> done = run.completed_of(event_kind::kUnresponsive);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].event.start_frame, 65);
  EXPECT_EQ(done[0].event.end_frame, 389);
  EXPECT_EQ(done[0].at_frame, 390);
  EXPECT_NEAR(done[0].event.value, 325 / 30.0, 1e-9);
  EXPECT_EQ(run.states[153], DriverState::kAlert);
  EXPECT_EQ(run.states[154], DriverState::kUnresponsive);
  EXPECT_EQ(run.states[389], DriverState::kUnresponsive);
  EXPECT_EQ(run.states[390], DriverState::kAlert);
  EXPECT_EQ(run.stats.fatigue.unresponsive, 1);
}

TEST(Unresponsive, NoiseDoesNotHideStillnessAndMovementIsNotStill) {
  // Still for 2.9 s of noisy samples: not yet (any seed).
  for (unsigned seed : {1u, 2u, 3u}) {
    const FatigueRun run = run_fatigue(still_period(60, 5 + 86, 1.5, seed));
    EXPECT_TRUE(run.onsets_of(event_kind::kUnresponsive).empty()) << seed;
  }
  // Alert driving: the head still, the eyes moving 6 deg every 0.7 s with +-1.5 deg noise.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> noise(-1.5, 1.5);
  FatigueSequence alert(30);
  alert.sway(0);
  for (int i = 0; i < 600; ++i) {
    Look l;
    l.eye_yaw = ((i / 21) % 2 == 0 ? 3 : -3) + noise(rng);
    l.eye_pitch = noise(rng);
    alert.add(l);
  }
  // A head that drifts 2 deg in 3 s with still, noisy eyes (a simulated alert driver).
  for (int i = 0; i < 300; ++i) {
    Look l;
    l.head_yaw = 2.0 * i / 90;
    l.eye_yaw = noise(rng), l.eye_pitch = noise(rng);
    alert.add(l);
  }
  const FatigueRun run = run_fatigue(alert);
  EXPECT_TRUE(run.onsets_of(event_kind::kUnresponsive).empty());
  EXPECT_TRUE(run.completed_of(event_kind::kUnresponsive).empty());
}

TEST(Unresponsive, FaceLostAfterTheHeadDroppedButNotAfterALevelHead) {
  FatigueSequence seq(30);
  seq.open(60);
  Look l;
  for (int i = 1; i <= 15; ++i) l.head_pitch = 0.4 * i, seq.add(l);  // 6 deg in 0.5 s, 60..74
  Look lost;
  lost.face = false;
  lost.closure = NAN;
  seq.frames(120, lost).open(30);  // faceless 75..194
  FatigueRun run = run_fatigue(seq);
  std::vector<Reported> on = run.onsets_of(event_kind::kUnresponsive);
  ASSERT_EQ(on.size(), 1u);
  EXPECT_EQ(on[0].event.start_frame, 75);
  EXPECT_EQ(on[0].at_frame, 164);
  const std::vector<Reported> done = run.completed_of(event_kind::kUnresponsive);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].event.end_frame, 194);
  EXPECT_NEAR(done[0].event.value, 4.0, 1e-9);
  EXPECT_EQ(run.states[100], DriverState::kUnknown);
  EXPECT_EQ(run.states[164], DriverState::kUnresponsive);

  FatigueSequence level(30);
  level.open(60).open(15).frames(120, lost).open(30);
  run = run_fatigue(level);
  EXPECT_TRUE(run.onsets_of(event_kind::kUnresponsive).empty());
  EXPECT_EQ(run.states[164], DriverState::kUnknown);
}

TEST(Unresponsive, EyesClosedWithTheHeadDown) {
  FatigueSequence seq(30);
  seq.open(90);
  Look l;
  l.closure = 1.0;
  for (int i = 1; i <= 10; ++i) l.head_yaw = i, l.head_pitch = 1.5 * i, seq.add(l);  // 90..99
  // Closed and at least 10 deg down from frame 96 (10.5 deg), up to 15; the head sways, so
  // it is not still.
  for (int i = 0; i < 120; ++i) l.head_yaw = (i / 10) % 2 ? 5 : -5, seq.add(l);  // 100..219
  seq.open(30);
  const FatigueRun run = run_fatigue(seq);
  const std::vector<Reported> on = run.onsets_of(event_kind::kUnresponsive);
  ASSERT_FALSE(on.empty());
  EXPECT_EQ(on[0].event.start_frame, 96);  // first frame >= 10 deg down (10.5 deg)
  EXPECT_EQ(on[0].at_frame, 96 + 89);
  ASSERT_EQ(run.completed_of(event_kind::kSleep).size(), 1u);
  // The state prefers unresponsive to asleep.
  EXPECT_EQ(run.states[150], DriverState::kAsleep);
  EXPECT_EQ(run.states[200], DriverState::kUnresponsive);
}

TEST(DriverStates, AlertDistractedAsleepDrowsyUnknown) {
  AnalyticsOptions o;
  o.drowsy_hold_s = 2;
  FatigueSequence seq(30);
  Look radio;
  radio.zone = "radio";
  Look lost;
  lost.face = false;
  lost.closure = NAN;
  seq.open(30).open(75, radio).open(30);  // off road at 30..104 (2 s at frame 89)
  seq.closed(40).open(90).frames(10, lost).open(10);
  // closed 135..174, open 175..264 (drowsy for 2 s after 175), faceless 265..274
  const FatigueRun run = run_fatigue(seq, o);
  EXPECT_EQ(run.states[0], DriverState::kAlert);
  EXPECT_EQ(run.states[88], DriverState::kAlert);
  EXPECT_EQ(run.states[89], DriverState::kDistracted);
  EXPECT_EQ(run.states[104], DriverState::kDistracted);
  EXPECT_EQ(run.states[105], DriverState::kAlert);
  EXPECT_EQ(run.states[163], DriverState::kAlert);   // 29 closed frames: not yet
  EXPECT_EQ(run.states[164], DriverState::kAsleep);  // 1.0 s
  EXPECT_EQ(run.states[174], DriverState::kAsleep);
  EXPECT_EQ(run.states[175], DriverState::kDrowsy);  // the microsleep completed
  // The microsleep ended at 175/30 s; drowsy while t + p - end <= 2 s.
  EXPECT_EQ(run.states[234], DriverState::kDrowsy);
  EXPECT_EQ(run.states[235], DriverState::kAlert);
  EXPECT_EQ(run.states[265], DriverState::kUnknown);
  EXPECT_EQ(run.states[275], DriverState::kAlert);
  EXPECT_STREQ(driver_state_name(DriverState::kUnresponsive), "unresponsive");
  EXPECT_STREQ(driver_state_name(DriverState::kDistracted), "distracted");
  EXPECT_STREQ(driver_state_name(DriverState::kUnknown), "unknown");
}

TEST(DriverStates, HighWindowedPerclosIsDrowsy) {
  AnalyticsOptions o;
  o.perclos_window_s = 2;
  FatigueSequence seq(10);
  seq.open(20);
  for (int i = 0; i < 4; ++i) seq.closed(1).open(4);
  const FatigueRun run = run_fatigue(seq, o);
  EXPECT_EQ(run.states[34], DriverState::kAlert);
  EXPECT_EQ(run.states[35], DriverState::kDrowsy);
}

TEST(FatigueEvents, InputsWithoutFatigueFieldsGiveNoFatigueEvents) {
  testing::ZoneSequence seq(30);
  seq.zone("road_center", 100).zone("radio", 90).zone("road_center", 100, 0.1);
  const testing::MonitorRun run = run_monitor(seq);
  for (const char* k : {event_kind::kMicrosleep, event_kind::kSleep, event_kind::kNod,
                        event_kind::kUnresponsive, event_kind::kPerclosHigh})
    EXPECT_TRUE(run.completed_of(k).empty() && run.onsets_of(k).empty()) << k;
  EXPECT_EQ(run.stats.fatigue.closure_known_frames, 0);
  EXPECT_TRUE(std::isnan(run.stats.fatigue.perclos));
}

}  // namespace
}  // namespace gazeflow
