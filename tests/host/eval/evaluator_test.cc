// Scores of evaluate_rows() on poses with known errors: zero for the truth itself, the
// injected offset or noise otherwise, plus robustness, zone and blink bookkeeping.
#include "host/eval/evaluator.h"

#include <gtest/gtest.h>

#include <random>

#include "engine/geometry/rotation.h"
#include "tests/host/eval/eval_fixtures.h"

namespace gazeflow {
namespace {

using testing::make_truth;
using testing::poses_from_truth;

EvalReport score(const std::vector<TruthRow>& truth, const std::vector<PoseRow>& poses,
                 int init_frame) {
  EvalReport r;
  const Status s = evaluate_rows(truth, poses, init_frame, EvalOptions{}, &r);
  EXPECT_TRUE(s.ok()) << s.message();
  return r;
}

int total_frames(const std::vector<BinError>& bins) {
  int n = 0;
  for (const auto& b : bins) n += b.frames;
  return n;
}

TEST(Evaluator, TruthItselfScoresZero) {
  const auto truth = make_truth(900);
  const int init = 12;
  const auto r = score(truth, poses_from_truth(truth, init), init);
  EXPECT_EQ(r.init_frame, init);
  EXPECT_EQ(r.frames_after_init, 900 - init);
  EXPECT_DOUBLE_EQ(r.success_rate, 1.0);
  ASSERT_EQ(r.yaw.size(), 4u);
  ASSERT_EQ(r.pitch.size(), 3u);
  ASSERT_EQ(r.roll.size(), 2u);
  for (const auto* bins : {&r.yaw, &r.pitch, &r.roll})
    for (const auto& b : *bins) {
      ASSERT_GT(b.frames, 0) << b.bin;  // the fixture sweeps through every bin
      EXPECT_NEAR(b.mean_abs_err, 0.0, 1e-9) << b.bin;
    }
  EXPECT_DOUBLE_EQ(r.yaw[0].thesis, 0.98);
  EXPECT_DOUBLE_EQ(r.yaw[3].thesis, 8.54);
  EXPECT_DOUBLE_EQ(r.pitch[2].thesis, 6.34);
  EXPECT_DOUBLE_EQ(r.roll[1].thesis, 1.75);
  EXPECT_EQ(r.yaw[3].bin, "[45,90]");
  EXPECT_EQ(r.geodesic_deg.count, 900 - init);
  EXPECT_NEAR(r.geodesic_deg.mean, 0.0, 1e-5);
  EXPECT_NEAR(r.geodesic_deg.p95, 0.0, 1e-5);
  EXPECT_NEAR(r.translation.residual_mm.max, 0.0, 1e-9);
  EXPECT_EQ(r.loss.lost_frames, 0);
  EXPECT_EQ(r.loss.events, 0);
  ASSERT_TRUE(r.zones.available);
  EXPECT_DOUBLE_EQ(r.zones.accuracy, 1.0);
  ASSERT_TRUE(r.blinks.available);
  EXPECT_GT(r.blinks.truth_blinks, 5);
  EXPECT_DOUBLE_EQ(r.blinks.precision, 1.0);
  EXPECT_DOUBLE_EQ(r.blinks.recall, 1.0);
  ASSERT_TRUE(r.gaze.available);
  EXPECT_GT(r.gaze.error_deg.count, 700);  // blink frames are not scored
  EXPECT_NEAR(r.gaze.error_deg.max, 0.0, 1e-6);
  ASSERT_TRUE(r.eye_open.available);
  EXPECT_NEAR(r.eye_open.mean_abs_err, 0.0, 1e-12);
  ASSERT_TRUE(r.distraction.available);
  EXPECT_NEAR(r.distraction.prc_diff, 0.0, 1e-12);
  EXPECT_NEAR(r.distraction.eyes_off_road_s_diff, 0.0, 1e-12);
  EXPECT_GT(r.distraction.eyes_off_road_s_truth, 1.0);  // the fixture looks at the mirrors
  EXPECT_EQ(r.distraction.blinks_estimate, r.distraction.blinks_truth);
  for (const EventMatch& m : r.distraction.events) {
    EXPECT_EQ(m.found, m.truth) << m.kind;
    EXPECT_EQ(m.estimated, m.truth) << m.kind;
    EXPECT_EQ(m.invented, 0) << m.kind;
  }
}

TEST(Evaluator, RotationIsScoredRelativeToInitFrame) {
  const auto truth = make_truth(300);
  const auto poses = poses_from_truth(truth, 40);
  // Scoring against a different reference frame must show the rotation between the two.
  const auto wrong = score(truth, poses, 41);
  const double between = rotation_angle_deg(
      rotation_from_ypr({truth[40].yaw_deg, truth[40].pitch_deg, truth[40].roll_deg}),
      rotation_from_ypr({truth[41].yaw_deg, truth[41].pitch_deg, truth[41].roll_deg}));
  ASSERT_GT(between, 0.5);
  EXPECT_NEAR(wrong.geodesic_deg.median, between, 1e-6);
}

TEST(Evaluator, ConstantYawOffsetScoresTheOffset) {
  const auto truth = make_truth(900);
  auto poses = poses_from_truth(truth, 0);
  for (auto& p : poses) p.yaw_deg += 2.0;
  const auto r = score(truth, poses, 0);
  for (const auto& b : r.yaw) EXPECT_NEAR(b.mean_abs_err, 2.0, 1e-9) << b.bin;
  for (const auto& b : r.pitch) EXPECT_NEAR(b.mean_abs_err, 0.0, 1e-9) << b.bin;
  for (const auto& b : r.roll) EXPECT_NEAR(b.mean_abs_err, 0.0, 1e-9) << b.bin;
  // Ry(y + 2) Rx Rz against Ry(y) Rx Rz differs by a 2 degree rotation about y.
  EXPECT_NEAR(r.geodesic_deg.mean, 2.0, 1e-6);
  EXPECT_NEAR(r.geodesic_deg.p95, 2.0, 1e-6);
  EXPECT_EQ(r.loss.lost_frames, 0);
}

TEST(Evaluator, GaussianYawNoiseScoresSigmaSqrtTwoOverPi) {
  const auto truth = make_truth(30000);
  auto poses = poses_from_truth(truth, 0);
  std::mt19937 rng(7);
  const double sigma = 1.5;
  std::normal_distribution<double> noise(0.0, sigma);
  for (auto& p : poses) p.yaw_deg += noise(rng);
  const auto r = score(truth, poses, 0);
  const double expected = sigma * std::sqrt(2.0 / M_PI);  // E|N(0, sigma^2)|
  int frames = 0;
  double weighted = 0;
  for (const auto& b : r.yaw) {
    ASSERT_GT(b.frames, 1000) << b.bin;
    EXPECT_NEAR(b.mean_abs_err, expected, 0.06) << b.bin;
    frames += b.frames;
    weighted += b.frames * b.mean_abs_err;
  }
  EXPECT_NEAR(weighted / frames, expected, 0.02);
  for (const auto& b : r.pitch) EXPECT_NEAR(b.mean_abs_err, 0.0, 1e-9) << b.bin;
}

TEST(Evaluator, HeadFrameTranslationOffsetIsRemoved) {
  const auto truth = make_truth(600);
  const cv::Vec3d offset(12, -25, 60);  // model centre in front of the head centre
  const auto r = score(truth, poses_from_truth(truth, 5, offset), 5);
  EXPECT_NEAR(r.translation.residual_mm.max, 0.0, 1e-6);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.translation.head_offset_mm[i], offset[i], 1e-6);
}

TEST(Evaluator, TranslationNoiseScoresMaxwellMean) {
  const auto truth = make_truth(20000);
  auto poses = poses_from_truth(truth, 0, {5, 5, 40});
  std::mt19937 rng(11);
  const double sigma = 2.0;
  std::normal_distribution<double> noise(0.0, sigma);
  for (auto& p : poses) p.tx_mm += noise(rng), p.ty_mm += noise(rng), p.tz_mm += noise(rng);
  const auto r = score(truth, poses, 0);
  // |N(0, sigma^2 I_3)| is Maxwell distributed with mean 2 sigma sqrt(2 / pi).
  EXPECT_NEAR(r.translation.residual_mm.mean, 2 * sigma * std::sqrt(2 / M_PI), 0.05);
  EXPECT_NEAR(r.translation.head_offset_mm[2], 40, 0.1);
}

TEST(Evaluator, LossesAndRecoveryTime) {
  const auto truth = make_truth(300);  // 30 fps
  auto poses = poses_from_truth(truth, 0);
  for (int f = 100; f < 110; ++f) poses[f].success = false;  // a 10-frame dropout
  poses[200].yaw_deg += 20;                                  // one grossly wrong pose
  const auto r = score(truth, poses, 0);
  EXPECT_NEAR(r.success_rate, 290.0 / 300.0, 1e-12);
  EXPECT_EQ(r.loss.lost_frames, 11);
  EXPECT_NEAR(r.loss.lost_fraction, 11.0 / 300.0, 1e-12);
  EXPECT_EQ(r.loss.events, 2);
  EXPECT_EQ(r.loss.recovered, 2);
  EXPECT_NEAR(r.loss.recover_max_s, 10.0 / 30.0, 1e-9);
  EXPECT_NEAR(r.loss.recover_mean_s, (10.0 + 1.0) / 2 / 30.0, 1e-9);
  EXPECT_NEAR(r.geodesic_deg.max, 20.0, 1e-6);
}

TEST(Evaluator, PerFrameTraceHoldsEachScoredFrame) {
  const auto truth = make_truth(120);
  auto poses = poses_from_truth(truth, 10);
  for (auto& p : poses) p.yaw_deg += 2.0;
  poses[50].success = false;
  EvalReport r;
  std::vector<EvalFrame> frames = {EvalFrame{}};  // replaced, not appended to
  ASSERT_TRUE(evaluate_rows(truth, poses, 10, EvalOptions{}, &r, {}, &frames).ok());
  ASSERT_EQ(frames.size(), 110u);  // the truth frames from init on
  EXPECT_EQ(static_cast<int>(frames.size()), r.frames_after_init);
  EXPECT_EQ(frames.front().frame, 10);
  EXPECT_DOUBLE_EQ(frames.front().time_s, truth[10].time_s);
  EXPECT_NEAR(frames.front().true_yaw_deg, 0.0, 1e-9);  // relative to the init pose
  int scored = 0;
  for (const EvalFrame& f : frames) {
    EXPECT_TRUE(std::isfinite(f.true_yaw_deg)) << f.frame;
    if (f.frame == 50) {
      EXPECT_TRUE(std::isnan(f.err_deg));
      EXPECT_TRUE(std::isnan(f.est_yaw_deg));
      continue;
    }
    ++scored;
    EXPECT_NEAR(f.err_deg, 2.0, 1e-6) << f.frame;
  }
  EXPECT_EQ(scored, r.geodesic_deg.count);
}

TEST(Evaluator, LossAtTheEndIsNotRecovered) {
  const auto truth = make_truth(100);
  auto poses = poses_from_truth(truth, 0);
  poses.resize(90);  // the pipeline stopped early: 10 truth frames have no pose row
  const auto r = score(truth, poses, 0);
  EXPECT_EQ(r.truth_without_pose, 10);
  EXPECT_EQ(r.matched_frames, 90);
  EXPECT_NEAR(r.success_rate, 0.9, 1e-12);
  EXPECT_EQ(r.loss.events, 1);
  EXPECT_EQ(r.loss.recovered, 0);
  EXPECT_TRUE(std::isnan(r.loss.recover_mean_s));
}

TEST(Evaluator, EquivalentAngleTriplesScoreZero) {
  const auto truth = make_truth(200);
  auto poses = poses_from_truth(truth, 0);
  // (yaw + 180, 180 - pitch, roll + 180) is the same rotation as (yaw, pitch, roll).
  for (auto& p : poses)
    p.yaw_deg += 180, p.pitch_deg = 180 - p.pitch_deg, p.roll_deg -= 180;
  const auto r = score(truth, poses, 0);
  for (const auto* bins : {&r.yaw, &r.pitch, &r.roll})
    for (const auto& b : *bins) EXPECT_NEAR(b.mean_abs_err, 0.0, 1e-6) << b.bin;
  EXPECT_NEAR(r.geodesic_deg.max, 0.0, 1e-5);
}

TEST(Evaluator, SuccessWithoutRotationCountsAsFailed) {
  const auto truth = make_truth(100);
  auto poses = poses_from_truth(truth, 0);
  poses[50].roll_deg = kNoValue;
  const auto r = score(truth, poses, 0);
  EXPECT_EQ(r.success_frames, 99);
  EXPECT_EQ(r.loss.lost_frames, 1);
  EXPECT_EQ(r.geodesic_deg.count, 99);
}

TEST(Evaluator, PoseRowsWithoutTruthAreCountedNotScored) {
  const auto truth = make_truth(100);
  auto poses = poses_from_truth(truth, 0);
  PoseRow extra = poses.back();
  extra.frame = 100;
  extra.yaw_deg += 50;
  poses.push_back(extra);
  const auto r = score(truth, poses, 0);
  EXPECT_EQ(r.poses_without_truth, 1);
  EXPECT_NEAR(r.geodesic_deg.max, 0.0, 1e-5);
}

TEST(Evaluator, NoModelMeansEveryFrameFailed) {
  const auto truth = make_truth(50);
  std::vector<PoseRow> poses(50);
  for (int i = 0; i < 50; ++i) poses[i].frame = i;
  const auto r = score(truth, poses, -1);
  EXPECT_EQ(r.init_frame, -1);
  EXPECT_EQ(r.frames_after_init, 50);
  EXPECT_DOUBLE_EQ(r.success_rate, 0.0);
  EXPECT_DOUBLE_EQ(r.loss.lost_fraction, 1.0);
  EXPECT_EQ(r.geodesic_deg.count, 0);
  EXPECT_EQ(total_frames(r.yaw), 0);
  EXPECT_TRUE(std::isnan(r.yaw[0].mean_abs_err));
}

TEST(Evaluator, InconsistentInputsAreErrors) {
  const auto truth = make_truth(20);
  const auto poses = poses_from_truth(truth, 0);
  EvalReport r;
  Status s = evaluate_rows(truth, poses, 25, EvalOptions{}, &r);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("init_frame 25"), std::string::npos) << s.message();
  auto dup = poses;
  dup.push_back(poses[3]);
  s = evaluate_rows(truth, dup, 0, EvalOptions{}, &r);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("poses.csv: frame 3 appears twice"), std::string::npos);
}

TEST(Evaluator, ZoneConfusionCountsMistakes) {
  const auto truth = make_truth(300);
  auto poses = poses_from_truth(truth, 0);
  int truth_zone_frames = 0, wrong = 0, open_frames = 0, wrong_open = 0;
  for (size_t i = 0; i < poses.size(); ++i) {
    const bool open = truth[i].eye_open >= 0.5;
    truth_zone_frames += !truth[i].zone.empty();
    open_frames += open && !truth[i].zone.empty();
    // Every 10th frame is wrong, and so is every blink frame (a held gaze gone astray).
    if (i % 10 == 0 || !open) {
      poses[i].zone = truth[i].zone == "road_center" ? "phone" : "";
      ++wrong;
      wrong_open += open;
    }
  }
  const auto r = score(truth, poses, 0);
  ASSERT_TRUE(r.zones.available);
  ASSERT_LT(open_frames, truth_zone_frames);  // the fixture blinks
  EXPECT_EQ(r.zones.frames, open_frames);
  EXPECT_EQ(r.zones.correct, open_frames - wrong_open);
  EXPECT_EQ(r.zones.all_frames, truth_zone_frames);
  EXPECT_EQ(r.zones.all_correct, truth_zone_frames - wrong);
  EXPECT_LT(r.zones.accuracy_all_frames, r.zones.accuracy);
  // Labels: sorted names, then the "no zone" column.
  ASSERT_EQ(r.zones.labels.size(), 5u);
  EXPECT_EQ(r.zones.labels.back(), kNoZone);
  EXPECT_EQ(r.zones.labels[3], "road_center");
  EXPECT_EQ(r.zones.labels[2], "phone");
  int total = 0, road_as_phone = r.zones.confusion[3][2];
  for (const auto& row : r.zones.confusion)
    for (int n : row) total += n;
  EXPECT_EQ(total, 300);
  EXPECT_GT(road_as_phone, 0);
  EXPECT_EQ(r.zones.confusion[2][3], 0);  // truth never says phone
}

TEST(Evaluator, NoZonesOrEyesInEstimateMeansNotAvailable) {
  const auto truth = make_truth(100);
  auto poses = poses_from_truth(truth, 0);
  for (auto& p : poses) {
    p.zone.clear(), p.eye_open_left = p.eye_open_right = kNoValue;
    p.gaze_d[0] = p.gaze_d[1] = p.gaze_d[2] = kNoValue;
  }
  const auto r = score(truth, poses, 0);
  EXPECT_FALSE(r.zones.available);
  EXPECT_FALSE(r.blinks.available);
  EXPECT_FALSE(r.gaze.available);
  EXPECT_FALSE(r.eye_open.available);
  EXPECT_FALSE(r.distraction.available);
}

}  // namespace
}  // namespace gazeflow
