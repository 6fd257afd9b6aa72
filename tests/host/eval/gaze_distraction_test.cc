// GazeEval, EyeOpenEval and DistractionEval: a known gaze angle from hand-written files, the
// frames excluded from gaze scoring, and distraction events found or invented.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <opencv2/calib3d.hpp>

#include "host/eval/distraction_metrics.h"
#include "host/eval/evaluator.h"
#include "host/eval/gaze_metrics.h"
#include "host/io/json.h"
#include "tests/host/eval/eval_fixtures.h"

namespace gazeflow {
namespace {

namespace fs = std::filesystem;

// `d` turned by `deg` about an axis perpendicular to it.
cv::Vec3d turned(const cv::Vec3d& d, double deg, const cv::Vec3d& towards) {
  cv::Vec3d axis = d.cross(towards);
  axis *= (deg * M_PI / 180) / cv::norm(axis);
  cv::Matx33d R;
  cv::Rodrigues(axis, R);
  return R * d;
}

TEST(GazeEval, FiveDegreesOffFromHandWrittenFiles) {
  testing::ScopedDir root("gaze_files");
  const fs::path session = root.path() / "session", out = root.path() / "out";
  fs::create_directories(session);
  fs::create_directories(out);
  // Head turned 30 deg left, eyes 30 deg right: the true gaze is straight at the camera,
  // (0,0,-1), only if the eye direction is composed with the head rotation.
  std::ofstream(session / "truth.csv")
      << kTruthHeader << "\n"
      << "0,0.0,30,0,0,0,0,700,-30,0,0.9,,0\n"
      << "1,0.0333333,30,0,0,0,0,700,-30,0,0.9,,0\n"
      << "2,0.0666667,30,0,0,0,0,700,-30,0,0.2,,0\n"  // eyes nearly closed: not scored
      << "3,0.1,30,0,0,0,0,700,-30,0,0.9,,1\n";       // occluded: not scored
  // Frame 0: 5 deg to the right (sin 5, 0, -cos 5); frame 1: 5 deg down; frames 2-3: 40 deg.
  const std::string pose = ",1,1,0,0,0,0,0,700,30,30,0.5,0,0,700,";
  std::ofstream(out / "poses.csv")
      << kPosesHeader << "," << kPosesExtraHeader << "\n"
      << "0,0.0" << pose << "0.0871557427476582,0,-0.996194698091746,0.9,0.9,,eyes,,\n"
      << "1,0.0333333" << pose << "0,0.0871557427476582,-0.996194698091746,0.9,0.9,,head,,\n"
      << "2,0.0666667" << pose << "0.642787609686539,0,-0.766044443118978,0.3,0.1,,held,,\n"
      << "3,0.1" << pose << "0.642787609686539,0,-0.766044443118978,,0.8,,eyes,,\n";
  std::ofstream(out / "summary.json")
      << testing::run_summary_text(session, "\"frames\": 4, \"init_frame\": 0");

  EvalReport r;
  const Status s = evaluate(session.string(), out.string(), &r);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_TRUE(r.gaze.available);
  EXPECT_EQ(r.gaze.error_deg.count, 2);
  EXPECT_NEAR(r.gaze.error_deg.mean, 5.0, 1e-9);
  EXPECT_NEAR(r.gaze.error_deg.median, 5.0, 1e-9);
  EXPECT_NEAR(r.gaze.error_deg.p90, 5.0, 1e-9);
  ASSERT_EQ(r.gaze.by_source.size(), 2u);  // held and the occluded eyes frame are excluded
  EXPECT_EQ(r.gaze.by_source.at("eyes").count, 1);
  EXPECT_EQ(r.gaze.by_source.at("head").count, 1);
  // Eye openness: |0.9-0.9|, |0.9-0.9|, |0.2-0.2| (mean of 0.3, 0.1), |0.9-0.8| (left only).
  ASSERT_TRUE(r.eye_open.available);
  EXPECT_EQ(r.eye_open.frames, 4);
  EXPECT_NEAR(r.eye_open.mean_abs_err, 0.1 / 4, 1e-12);
  EXPECT_FALSE(r.distraction.available);  // the truth names no zone

  json::Value v;
  ASSERT_TRUE(json::parse_file((out / "eval.json").string(), &v).ok());
  const json::Value* g = v.find("gaze");
  ASSERT_TRUE(g && g->is_object());
  EXPECT_NEAR(g->find("mean_deg")->number, 5.0, 1e-9);
  EXPECT_EQ(g->find("frames")->number, 2);
  EXPECT_NEAR(g->find("by_source")->find("head")->find("p90_deg")->number, 5.0, 1e-9);
  EXPECT_TRUE(v.find("distraction")->is_null());
}

TEST(GazeEval, SplitBySourceAndGeneralOrientation) {
  auto truth = testing::make_truth(300);
  auto poses = testing::poses_from_truth(truth, 0);
  int eyes = 0, head = 0;
  for (size_t i = 0; i < poses.size(); ++i) {
    const cv::Vec3d d = testing::truth_gaze(truth[i]);
    const bool from_head = i % 3 == 0;
    const cv::Vec3d e = turned(d, from_head ? 8.0 : 2.0, {0.3, 1, 0.2});
    for (int k = 0; k < 3; ++k) poses[i].gaze_d[k] = e[k];
    poses[i].gaze_source = from_head ? "head" : "eyes";
    if (truth[i].eye_open >= 0.5) (from_head ? head : eyes) += 1;
  }
  EvalReport r;
  ASSERT_TRUE(evaluate_rows(truth, poses, 0, EvalOptions{}, &r).ok());
  EXPECT_EQ(r.gaze.error_deg.count, eyes + head);
  EXPECT_NEAR(r.gaze.error_deg.mean, (2.0 * eyes + 8.0 * head) / (eyes + head), 1e-9);
  EXPECT_NEAR(r.gaze.error_deg.p90, 8.0, 1e-9);
  EXPECT_NEAR(r.gaze.by_source.at("eyes").mean, 2.0, 1e-9);
  EXPECT_NEAR(r.gaze.by_source.at("head").median, 8.0, 1e-9);
  EXPECT_EQ(r.gaze.by_source.at("head").count, head);
}

TEST(GazeEval, AngleBetweenDirections) {
  EXPECT_NEAR(direction_angle_deg({0, 0, -1}, {0, 0, -2}), 0.0, 1e-12);
  EXPECT_NEAR(direction_angle_deg({1, 0, 0}, {0, 1, 0}), 90.0, 1e-12);
  EXPECT_NEAR(direction_angle_deg({0, 0, -1}, {0, 0, 1}), 180.0, 1e-12);
  EXPECT_TRUE(std::isnan(direction_angle_deg({0, 0, 0}, {0, 0, 1})));
  TruthRow t;
  t.yaw_deg = 90;  // the face (and eyes at rest) turned to the camera's -x
  EXPECT_NEAR(cv::norm(true_gaze_direction(t) - cv::Vec3d(-1, 0, 0)), 0.0, 1e-12);
}

// 12 s at 30 fps on the road centre with one true 2.5 s mirror glance (frames 90-164).
std::vector<TruthRow> glance_truth() {
  std::vector<TruthRow> truth;
  for (int i = 0; i < 360; ++i) {
    TruthRow t;
    t.frame = i;
    t.time_s = i / 30.0;
    t.tz_mm = 700;
    t.eye_open = 0.9;
    t.zone = i >= 90 && i < 165 ? "mirror_left" : "road_center";
    truth.push_back(t);
  }
  return truth;
}

TEST(DistractionEval, FindsTheTrueGlanceAndFlagsAnInventedOne) {
  const auto truth = glance_truth();
  auto poses = testing::poses_from_truth(truth, 0);
  for (int i = 0; i < 360; ++i) {
    // The estimate sees the mirror glance 0.3 s late and invents a 2.5 s phone glance.
    poses[i].zone = i >= 99 && i < 174 ? "mirror_left"
                    : i >= 240 && i < 315 ? "phone"
                                          : "road_center";
  }
  EvalReport r;
  ASSERT_TRUE(evaluate_rows(truth, poses, 0, EvalOptions{}, &r).ok());
  const DistractionEval& d = r.distraction;
  ASSERT_TRUE(d.available);
  EXPECT_EQ(d.frames, 360);
  EXPECT_NEAR(d.prc_truth, 285.0 / 360, 1e-12);
  EXPECT_NEAR(d.prc_estimate, 210.0 / 360, 1e-12);
  EXPECT_NEAR(d.prc_diff, -75.0 / 360, 1e-12);
  EXPECT_NEAR(d.eyes_off_road_s_truth, 2.5, 1e-9);
  EXPECT_NEAR(d.eyes_off_road_s_estimate, 5.0, 1e-9);
  EXPECT_NEAR(d.eyes_off_road_s_diff, 2.5, 1e-9);
  const EventMatch* glance = nullptr;
  for (const EventMatch& m : d.events) {
    EXPECT_NE(m.kind, "blink");  // BlinkEval scores blinks
    if (m.kind == "off_road_glance") glance = &m;
  }
  ASSERT_NE(glance, nullptr);
  EXPECT_EQ(glance->truth, 1);
  EXPECT_EQ(glance->found, 1);
  EXPECT_EQ(glance->estimated, 2);
  EXPECT_EQ(glance->invented, 1);

  // Without a gaze in the estimate there is nothing to analyse.
  for (auto& p : poses) p.gaze_d[0] = kNoValue;
  ASSERT_TRUE(evaluate_rows(truth, poses, 0, EvalOptions{}, &r).ok());
  EXPECT_FALSE(r.distraction.available);
}

TEST(DistractionEval, TruthTimesThatDoNotIncreaseAreAnError) {
  auto truth = glance_truth();
  const auto poses = testing::poses_from_truth(truth, 0);
  truth[50].time_s = truth[49].time_s;
  EvalReport r;
  const Status s = evaluate_rows(truth, poses, 0, EvalOptions{}, &r);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message().rfind("truth.csv: distraction analytics: frame 50", 0), 0u)
      << s.message();
}

TEST(DistractionEval, MatchToleranceWidensBothEvents) {
  auto ev = [](double start, double end) {
    Event e;
    e.kind = "off_road_glance";
    e.start_s = start;
    e.end_s = end;
    return e;
  };
  const std::vector<Event> truth{ev(2.0, 4.5)};
  // 0.9 s apart: both widened by 0.5 s they overlap; 1.1 s apart they do not.
  EventMatch near = match_events("off_road_glance", truth, {ev(5.4, 7.0)}, 0.5);
  EXPECT_EQ(near.found, 1);
  EXPECT_EQ(near.invented, 0);
  EventMatch far = match_events("off_road_glance", truth, {ev(5.6, 7.0), ev(0.0, 0.9)}, 0.5);
  EXPECT_EQ(far.found, 0);
  EXPECT_EQ(far.estimated, 2);
  EXPECT_EQ(far.invented, 2);
  // Another kind never matches.
  EventMatch other = match_events("eyes_closed", truth, {ev(2.0, 4.5)}, 0.5);
  EXPECT_EQ(other.truth, 0);
  EXPECT_EQ(other.estimated, 0);
}

}  // namespace
}  // namespace gazeflow
