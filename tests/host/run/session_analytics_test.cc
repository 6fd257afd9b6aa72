// The distraction analytics of a session output: FrameResult -> GazeSample, events.csv written
// as events complete (a glance still open at the end closed by finish), and the summary.json
// keys "statistics" and "gaze".
#include "host/run/session_analytics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "host/io/json.h"
#include "host/run/distraction_summary.h"
#include "host/run/session_output.h"
#include "host/run/summary.h"

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

class ScopedDir {
 public:
  explicit ScopedDir(const std::string& name)
      : path_((fs::temp_directory_path() /
               ("gazeflow_analytics_" + name + "_" + std::to_string(::getpid())))
                  .string()) {
    fs::remove_all(path_);
  }
  ~ScopedDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

FrameResult frame(int i, const std::string& zone, double open = 0.9,
                  GazeSource source = GazeSource::kEyes) {
  FrameResult r;
  r.frame = i;
  r.time_s = i / 30.0;
  r.success = true;
  r.state = TrackerState::kTracking;
  // A driver's head keeps moving: a still one for 3 s is an unresponsive driver.
  r.rotation.yaw_deg = 10 * std::sin(i / 10.0);
  r.gaze.source = source;
  r.gaze.zone_name = zone;
  r.gaze.eye_open[0] = r.gaze.eye_open[1] = open;
  r.gaze.ocular_radius_mm = 11.0 + i * 0.01;
  r.gaze.radius_converged = i > 100;
  return r;
}

TEST(SessionAnalytics, GazeSampleRule) {
  FrameResult r = frame(4, "phone");
  r.gaze.eye_open[0] = 0.2;
  r.gaze.eye_open[1] = 0.6;
  GazeSample g = gaze_sample(r);
  EXPECT_EQ(g.frame, 4);
  EXPECT_TRUE(g.valid);
  EXPECT_EQ(g.zone, "phone");
  EXPECT_DOUBLE_EQ(g.eye_open, 0.4);
  r.gaze.eye_open[0] = NAN;  // one eye unknown: the other alone
  EXPECT_DOUBLE_EQ(gaze_sample(r).eye_open, 0.6);
  r.gaze.eye_open[1] = NAN;
  EXPECT_TRUE(std::isnan(gaze_sample(r).eye_open));
  r.gaze.source = GazeSource::kNone;  // a pose without a gaze is no gaze sample
  EXPECT_FALSE(gaze_sample(r).valid);
  EXPECT_EQ(gaze_sample(r).zone, "");
  r = frame(5, "phone");
  r.success = false;
  EXPECT_FALSE(gaze_sample(r).valid);
}

// 2 s on the road with a 3-frame blink and a frame without a pose, then a mirror glance
// that is still going when the session ends after 4.5 s.
TEST(SessionAnalytics, EventsAndStatisticsThroughTheOutput) {
  ScopedDir dir("output");
  AnalyticsSetup setup;
  setup.tasks = {{"mirror check", 1.0, 4.0, "mirror_left"}};
  SessionOutput out;
  ASSERT_TRUE(out.open(dir.path(), setup).ok());
  ASSERT_NE(out.analytics(), nullptr);
  EXPECT_EQ(lines(out.events_path()), std::vector<std::string>{kEventsCsvHeader});

  for (int i = 0; i < 135; ++i) {
    FrameResult r = i < 60 ? frame(i, "road_center") : frame(i, "mirror_left");
    if (i >= 20 && i <= 22) r = frame(i, "road_center", 0.1, GazeSource::kHeld);
    if (i == 10) {
      r = FrameResult{};
      r.frame = i;
      r.time_s = i / 30.0;
      r.state = TrackerState::kLost;
    }
    ASSERT_TRUE(out.write(r).ok()) << i;
    // The blink is on disk as soon as the eyes open again, not at the end of the session.
    if (i == 23) {
      ASSERT_EQ(lines(out.events_path()).size(), 2u);
    }
  }
  EXPECT_EQ(lines(out.events_path()).size(), 2u);  // the glance is still open
  ASSERT_TRUE(out.finish().ok());
  ASSERT_TRUE(out.finish().ok());  // once only: no duplicate rows
  const std::vector<std::string> csv = lines(out.events_path());
  ASSERT_EQ(csv.size(), 3u);
  EXPECT_EQ(csv[1], "20,0.666667,22,0.766667,blink,,0.100000");
  EXPECT_EQ(csv[2], "60,2.000000,134,4.500000,off_road_glance,mirror_left,2.500000");
  EXPECT_EQ(out.analytics()->events_written(), 2);
  // Each row carries the driver state after its frame: looking at the mirror for 2.5 s is
  // a distracted driver, the frame without a pose an unknown one.
  const std::vector<std::string> poses = lines(out.poses_path());
  ASSERT_EQ(poses.size(), 136u);
  EXPECT_EQ(poses[1].substr(poses[1].rfind(',') + 1), "alert");
  EXPECT_EQ(poses[11].substr(poses[11].rfind(',') + 1), "unknown");
  EXPECT_EQ(poses[135].substr(poses[135].rfind(',') + 1), "distracted");

  RunSummary sum;
  sum.statistics = out.analytics()->statistics();
  sum.gaze = out.analytics()->gaze();
  json::Value v;
  ASSERT_TRUE(json::parse(summary_json(sum), &v).ok());
  const json::Value* st = v.find("statistics");
  ASSERT_TRUE(st && st->is_object());
  for (const char* k : {"frames", "valid_frames", "duration_s", "valid_s", "prc",
                        "prc_window_min", "prc_window_max", "eyes_off_road_s", "blinks",
                        "blink_rate_per_min", "closed_s", "zones", "event_counts", "tasks"})
    EXPECT_NE(st->find(k), nullptr) << k;
  EXPECT_EQ(st->find("frames")->number, 135);
  EXPECT_EQ(st->find("valid_frames")->number, 134);
  EXPECT_NEAR(st->find("prc")->number, 59.0 / 134, 1e-9);  // JSON keeps 10 digits
  EXPECT_TRUE(st->find("prc_window_min")->is_null());  // shorter than the 60 s window
  EXPECT_NEAR(st->find("eyes_off_road_s")->number, 2.5, 1e-9);
  EXPECT_EQ(st->find("blinks")->number, 1);
  EXPECT_NEAR(st->find("closed_s")->number, 0.1, 1e-9);
  const auto& zones = st->find("zones")->array;
  ASSERT_EQ(zones.size(), 2u);
  EXPECT_EQ(zones[0].find("zone")->string, "mirror_left");
  EXPECT_EQ(zones[0].find("glances")->number, 1);
  EXPECT_NEAR(zones[0].find("glance_max_s")->number, 2.5, 1e-9);
  for (const char* k : {"dwell_s", "glance_total_s", "glance_mean_s", "glance_frequency_per_min"})
    EXPECT_NE(zones[0].find(k), nullptr) << k;
  const json::Value* counts = st->find("event_counts");
  EXPECT_EQ(counts->find("off_road_glance")->number, 1);
  EXPECT_EQ(counts->find("blink")->number, 1);
  EXPECT_EQ(counts->find("long_distraction")->number, 0);  // every kind is listed
  const auto& tasks = st->find("tasks")->array;
  ASSERT_EQ(tasks.size(), 1u);
  EXPECT_EQ(tasks[0].find("label")->string, "mirror check");
  EXPECT_NEAR(tasks[0].find("reaction_s")->number, 1.0, 1e-9);  // dwell starts at 2.0 s
  EXPECT_EQ(tasks[0].find("frames")->number, 90);               // 1.0 <= t < 4.0

  const json::Value* gaze = v.find("gaze");
  ASSERT_TRUE(gaze && gaze->is_object());
  EXPECT_NEAR(gaze->find("ocular_radius_mm")->number, 11.0 + 134 * 0.01, 1e-9);
  EXPECT_TRUE(gaze->find("radius_converged")->boolean);
  const json::Value* by = gaze->find("frames");
  EXPECT_EQ(by->find("none")->number, 1);
  EXPECT_EQ(by->find("held")->number, 3);
  EXPECT_EQ(by->find("eyes")->number, 131);
  EXPECT_EQ(by->find("head")->number, 0);

  const std::string text = distraction_summary(*sum.statistics, 1);
  EXPECT_NE(text.find("eyes off road 2.5 s"), std::string::npos) << text;
  EXPECT_NE(text.find("glances: mirror_left 1 (2.5 s);"), std::string::npos) << text;
  EXPECT_NE(text.find("off_road_glance 1"), std::string::npos) << text;
}

TEST(SessionAnalytics, WithoutAnalyticsNoEventsFileAndNoKeys) {
  ScopedDir dir("off");
  fs::create_directories(dir.path());
  // An earlier run's folder (its poses.csv says so) with its events.csv.
  std::ofstream(dir.path() + "/poses.csv") << kPosesHeader << "\n";
  std::ofstream(dir.path() + "/events.csv") << "left over from an earlier run\n";
  SessionOutput out;
  ASSERT_TRUE(out.open(dir.path()).ok());
  ASSERT_TRUE(out.write(frame(0, "road_center")).ok());
  ASSERT_TRUE(out.finish().ok());
  EXPECT_EQ(out.analytics(), nullptr);
  EXPECT_FALSE(fs::exists(dir.path() + "/events.csv"));
  json::Value v;
  ASSERT_TRUE(json::parse(summary_json(RunSummary{}), &v).ok());
  EXPECT_EQ(v.find("statistics"), nullptr);
  EXPECT_EQ(v.find("gaze"), nullptr);
}

TEST(SessionAnalytics, BadTaskIsAnErrorNamingTheEventsFile) {
  ScopedDir dir("badtask");
  AnalyticsSetup setup;
  setup.tasks = {{"", 1.0, 2.0, ""}};
  SessionOutput out;
  const Status s = out.open(dir.path(), setup);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(dir.path() + "/events.csv"), std::string::npos) << s.message();
}

TEST(SessionAnalytics, FramesOutOfOrderAreAnError) {
  ScopedDir dir("order");
  SessionOutput out;
  ASSERT_TRUE(out.open(dir.path(), AnalyticsSetup{}).ok());
  ASSERT_TRUE(out.write(frame(5, "road_center")).ok());
  const Status s = out.write(frame(5, "road_center"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("events.csv"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace gazeflow
