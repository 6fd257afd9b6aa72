// Simulator sessions: determinism, the files written and read back, errors, occlusion truth.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "host/io/rig_yaml.h"
#include "host/io/truth_csv.h"
#include "host/io/zones_yaml.h"
#include "host/sim/simulator.h"
#include "sim_test_util.h"

namespace gazeflow {
namespace {

TEST(SimSession, SameSeedSamePixelsAndTruth) {
  SimOptions o = test::reduced_options("driving", 3);
  o.seed = 7;
  std::unique_ptr<Simulator> a, b, c;
  ASSERT_TRUE(Simulator::Create(o, &a).ok());
  ASSERT_TRUE(Simulator::Create(o, &b).ok());
  o.seed = 8;
  ASSERT_TRUE(Simulator::Create(o, &c).ok());
  for (int f : {0, 95, 300}) {
    cv::Mat la, ra, lb, rb, lc, rc;
    TruthRow ta, tb, tc;
    a->render(f, &la, &ra, &ta);
    b->render(f, &lb, &rb, &tb);
    EXPECT_EQ(cv::norm(la, lb, cv::NORM_INF), 0) << f;
    EXPECT_EQ(cv::norm(ra, rb, cv::NORM_INF), 0) << f;
    EXPECT_EQ(format_truth_row(ta), format_truth_row(tb));
    if (f == 300) {
      c->render(f, &lc, &rc, &tc);
      EXPECT_GT(cv::norm(ra, rc, cv::NORM_L1), 0);  // another seed, another session
      EXPECT_NE(format_truth_row(ta), format_truth_row(tc));
    }
  }
  // Random access gives the same frame as sequential rendering.
  cv::Mat l1, r1, l2, r2;
  a->render(95, &l1, &r1, nullptr);
  b->render(96, &l2, &r2, nullptr);
  b->render(95, &l2, &r2, nullptr);
  EXPECT_EQ(cv::norm(r1, r2, cv::NORM_INF), 0);
}

TEST(SimSession, WritesFilesThatReadBack) {
  SimOptions o = test::reduced_options("yaw_sweep", 4);
  o.seconds = 2;
  const std::string dir = ::testing::TempDir() + "/sim_session_rb";
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(render_session(o, dir).ok());
  StereoRig rig;
  ASSERT_TRUE(load_rig(dir + "/rig.yml", &rig).ok());
  std::unique_ptr<Simulator> sim;
  ASSERT_TRUE(Simulator::Create(o, &sim).ok());
  const StereoRig want = sim->rig();
  EXPECT_EQ(rig.image_width, o.width);
  EXPECT_LT(cv::norm(rig.right.K - want.right.K), 1e-9);
  EXPECT_LT(cv::norm(rig.R - want.R), 1e-12);
  EXPECT_LT(cv::norm(rig.T - want.T), 1e-9);
  // Physically converging: the left camera at -x, its optical axis turned towards +x.
  const cv::Vec3d c_left = -(rig.R.t() * rig.T), axis_left = rig.R.t() * cv::Vec3d(0, 0, 1);
  EXPECT_NEAR(c_left[0], -200, 1e-9);
  EXPECT_NEAR(std::acos(axis_left[2]) * 180 / M_PI, 15, 1e-9);
  EXPECT_GT(axis_left[0], 0);

  std::vector<Zone> zones;
  ASSERT_TRUE(load_zones(dir + "/zones.yml", &zones).ok());
  const auto def = default_cabin_zones();
  ASSERT_EQ(zones.size(), def.size());
  for (size_t i = 0; i < zones.size(); ++i) {
    EXPECT_EQ(zones[i].name, def[i].name);
    EXPECT_LT(cv::norm(zones[i].center - def[i].center), 1e-9);
    EXPECT_EQ(zones[i].radius_deg, def[i].radius_deg);
  }
  std::vector<TruthRow> rows;
  ASSERT_TRUE(read_truth_csv(dir + "/truth.csv", &rows).ok());
  ASSERT_EQ(static_cast<int>(rows.size()), 60);
  {
    std::ifstream in(dir + "/truth.csv");
    std::string header, row0;
    std::getline(in, header);
    std::getline(in, row0);
    EXPECT_EQ(header, std::string(kTruthBaseHeader) + ",closure_right,closure_left");
    EXPECT_EQ(row0.substr(row0.size() - 6), ",0,0,0");  // not occluded, both eyes open
  }
  for (int f : {0, 59}) {
    const TruthRow t = sim->truth(f);
    EXPECT_EQ(rows[f].frame, f);
    EXPECT_NEAR(rows[f].yaw_deg, t.yaw_deg, 1e-6);
    EXPECT_NEAR(rows[f].tz_mm, t.tz_mm, 1e-6);
    EXPECT_EQ(rows[f].zone, t.zone);
    // Both eyes share the lids: closure = 1 - eye_open, per eye.
    EXPECT_NEAR(rows[f].closure_right, 1 - t.eye_open, 1e-9);
    EXPECT_NEAR(rows[f].closure_left, 1 - t.eye_open, 1e-9);
    EXPECT_EQ(t.closure_right, 1 - t.eye_open);
    EXPECT_EQ(t.closure_left, t.closure_right);
    cv::Mat img = cv::imread(dir + "/right/" + cv::format("%06d.png", f), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(img.empty());
    EXPECT_EQ(img.type(), CV_8UC1);
    EXPECT_EQ(img.cols, o.width);
  }
  double max_yaw = -1e9;
  for (const auto& r : rows) max_yaw = std::max(max_yaw, r.yaw_deg);
  EXPECT_GT(max_yaw, 45);  // the (time-compressed) sweep ran
}

TEST(SimSession, BadScenarioIsAnError) {
  SimOptions o;
  o.scenario = "moonwalk";
  std::unique_ptr<Simulator> sim;
  const Status s = Simulator::Create(o, &sim);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("moonwalk"), std::string::npos);
  EXPECT_FALSE(render_session(o, ::testing::TempDir() + "/sim_bad").ok());
  SimOptions b;
  b.baseline_mm = -3;
  EXPECT_FALSE(b.Check().ok());
}

TEST(SimSession, CliRejectsBadInputAndPrintsHelp) {
  const std::string bin = GAZEFLOW_BINARY;
  const std::string out = ::testing::TempDir() + "/sim_cli";
  EXPECT_NE(std::system((bin + " synth --scenario nope --out " + out + " 2>/dev/null").c_str()), 0);
  EXPECT_NE(std::system((bin + " synth --scenario driving --out " + out + " --bogus 1 2>/dev/null").c_str()), 0);
  EXPECT_EQ(std::system((bin + " synth --help >/dev/null").c_str()), 0);
}

// Standard output of a command line.
std::string output_of(const std::string& command) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (!p) return out;
  char buf[512];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  pclose(p);
  return out;
}

TEST(SimSession, HelpListsEveryScenarioWithItsLengthAndTheExpressionKnob) {
  const std::string bin = GAZEFLOW_BINARY;
  const std::string synth = output_of(bin + " synth --help");
  const std::string demo = output_of(bin + " demo --help");
  for (const auto& name : sim_scenario_names()) {
    const std::string with_length = name + " (";
    EXPECT_NE(synth.find(with_length), std::string::npos) << name << " in synth --help";
    EXPECT_NE(demo.find(with_length), std::string::npos) << name << " in demo --help";
  }
  EXPECT_NE(synth.find("talking (30 s"), std::string::npos);
  EXPECT_NE(synth.find("pitch_wide (15 s"), std::string::npos);
  EXPECT_NE(synth.find("sweep_repeat (30 s"), std::string::npos);
  EXPECT_NE(synth.find("--expressions SCALE"), std::string::npos);
  const std::string out = ::testing::TempDir() + "/sim_cli_expr";
  EXPECT_NE(std::system((bin + " synth --scenario talking --out " + out +
                         " --expressions 3 2>/dev/null").c_str()), 0);
}

TEST(SimSession, NightHandsMarkFramesOccluded) {
  SimOptions o = test::reduced_options("night", 4);
  std::unique_ptr<Simulator> sim;
  ASSERT_TRUE(Simulator::Create(o, &sim).ok());
  int occluded = 0, hand_frames = 0, clear_checked = 0;
  cv::Mat l, r;
  TruthRow t;
  for (int f = 0; f < sim->frame_count(); f += 3) {
    const bool hand = sim->state(f).hand;
    if (!hand && (f % 60 != 0)) continue;  // sample the hand-free frames sparsely
    sim->render(f, &l, &r, &t);
    if (hand) {
      ++hand_frames;
      occluded += t.occluded;
    } else {
      EXPECT_FALSE(t.occluded) << f;
      ++clear_checked;
    }
  }
  EXPECT_GE(hand_frames, 20);
  EXPECT_GE(occluded, 8);  // the hand crosses the face in each pass
  EXPECT_GT(clear_checked, 10);
}

TEST(SimSession, DrivingVisitsSeveralZonesAndBlinks) {
  SimOptions o = test::reduced_options("driving", 4);
  std::unique_ptr<Simulator> sim;
  ASSERT_TRUE(Simulator::Create(o, &sim).ok());
  std::set<std::string> zones;
  double min_open = 1;
  for (int f = 0; f < sim->frame_count(); ++f) {
    const TruthRow t = sim->truth(f);
    if (!t.zone.empty()) zones.insert(t.zone);
    min_open = std::min(min_open, t.eye_open);
    if (f < 30) {  // the frontal start
      EXPECT_EQ(t.yaw_deg, 0);
      EXPECT_EQ(t.eye_open, 1);
    }
  }
  EXPECT_TRUE(zones.count("road_center"));
  EXPECT_GE(zones.size(), 4u);
  EXPECT_LT(min_open, 0.05);
}

}  // namespace
}  // namespace gazeflow
