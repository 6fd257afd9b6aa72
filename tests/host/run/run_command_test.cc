// `gazeflow run` / `gazeflow batch` end to end on a short simulated session (45 frames of
// `driving`), and their handling of bad input: exit codes and one-line errors naming files.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "engine/analytics/event.h"
#include "host/io/json.h"
#include "host/io/poses_csv.h"
#include "host/sim/simulator.h"
#include "tests/host/run/cli_fixture.h"

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

class RunCommand : public CliFixture {};

TEST_F(RunCommand, WritesOneRowPerFrameAndSummary) {
  const fs::path out = root_ / "out_run";
  const Result r = gazeflow("run " + session_ + " -o " + out.string() + " --backend cpu");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("gazeflow: "), std::string::npos) << "backend log line missing";
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "progress line on a non-terminal";

  const std::string csv = slurp(out / "poses.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), std::string(kPosesHeader) + "," + kPosesExtraHeader);
  EXPECT_EQ(count_lines(csv), kFrames + 1);
  std::vector<PoseRow> rows;
  ASSERT_TRUE(read_poses_csv((out / "poses.csv").string(), &rows).ok());
  ASSERT_EQ(rows.size(), static_cast<size_t>(kFrames));
  int with_pose = 0;
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_EQ(rows[i].frame, i);
    with_pose += rows[i].success;
  }

  const json::Value s = summary(out);
  ASSERT_TRUE(s.find("init_frame") && s.find("init_frame")->is_number());
  EXPECT_GE(s.find("init_frame")->number, 0);
  EXPECT_EQ(s.find("frames")->number, kFrames);
  EXPECT_EQ(s.find("frames_with_pose")->number, with_pose);
  EXPECT_GT(with_pose, kFrames / 2) << "the tracker lost the simulated face";
  EXPECT_GE(s.find("models_built")->number, 1);
  EXPECT_EQ(s.find("backend")->string, "cpu");
  EXPECT_EQ(s.find("pose_solver")->string, "lm");
  EXPECT_GT(s.find("fps")->number, 0);
  EXPECT_EQ(s.find("error"), nullptr);
  for (const char* k : {"success_rate_after_init", "losses", "reacquired", "device", "wall_s"})
    EXPECT_NE(s.find(k), nullptr) << k;

  // The gaze stage is on by default: events.csv (at least its header) and the analytics keys.
  const std::string events = slurp(out / "events.csv");
  EXPECT_EQ(events.substr(0, events.find('\n')), kEventsCsvHeader);
  const json::Value* st = s.find("statistics");
  ASSERT_TRUE(st && st->is_object());
  EXPECT_EQ(st->find("frames")->number, kFrames);
  EXPECT_TRUE(st->find("event_counts")->is_object());
  ASSERT_TRUE(s.find("gaze") && s.find("gaze")->is_object());
  double by_source = 0;
  for (const auto& [name, n] : s.find("gaze")->find("frames")->object) by_source += n.number;
  EXPECT_EQ(by_source, kFrames);
}

TEST_F(RunCommand, GazeOffWritesNoAnalytics) {
  const fs::path out = root_ / "out_gaze_off";
  const Result r = gazeflow("run " + session_ + " -o " + out.string() +
                            " --backend cpu --max-frames 6 --gaze off");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "events.csv"));
  const json::Value s = summary(out);
  EXPECT_EQ(s.find("statistics"), nullptr);
  EXPECT_EQ(s.find("gaze"), nullptr);
}

// --export openface writes every poses.csv row in OpenFace's columns (docs/openface.md).
TEST_F(RunCommand, ExportOpenFaceWritesEveryRowInItsColumns) {
  const fs::path out = root_ / "out_openface";
  const Result r = gazeflow("run " + session_ + " -o " + out.string() +
                            " --backend cpu --max-frames 12 --export openface");
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<PoseRow> rows;
  ASSERT_TRUE(read_poses_csv((out / "poses.csv").string(), &rows).ok());
  std::ifstream in(out / "openface.csv");
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line.rfind("frame,face_id,timestamp,confidence,success,gaze_0_x", 0), 0u) << line;
  EXPECT_NE(line.find(",pose_Tx,pose_Ty,pose_Tz,pose_Rx,pose_Ry,pose_Rz"), std::string::npos);
  size_t n = 0, with_pose = 0;
  for (; std::getline(in, line); ++n) {
    ASSERT_LT(n, rows.size());
    std::vector<double> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(std::stod(cell));
    ASSERT_EQ(f.size(), 19u) << line;
    EXPECT_EQ(f[0], rows[n].frame);
    EXPECT_EQ(f[4], rows[n].success ? 1 : 0);
    if (!rows[n].success) continue;
    ++with_pose;
    EXPECT_NEAR(f[15], rows[n].tz_mm, 0.05);                     // pose_Tz, mm
    // pose_Ry = asin(R02) of R = Ry(yaw) Rx(pitch) Rz(roll), in radians to 3 decimals.
    const double deg = M_PI / 180;
    EXPECT_NEAR(f[17], std::asin(std::sin(rows[n].yaw_deg * deg) * std::cos(rows[n].pitch_deg * deg)),
                6e-4);
  }
  EXPECT_EQ(n, rows.size());
  EXPECT_GT(with_pose, 0u);
  EXPECT_EQ(summary(out).find("options")->find("export")->string, "openface");
  // A run without the option leaves no stale openface.csv behind.
  ASSERT_EQ(gazeflow("run " + session_ + " -o " + out.string() + " --backend cpu --max-frames 4").code, 0);
  EXPECT_FALSE(fs::exists(out / "openface.csv"));
  EXPECT_EQ(gazeflow("run " + session_ + " -o x --export openfaces").code, 2);
}

TEST_F(RunCommand, BadTasksFileNamesFileAndLine) {
  const std::string tasks = (root_ / "tasks_bad.csv").string();
  std::ofstream(tasks) << "label,start_s,end_s,zone\nradio,1,2,gps\nradio,x,,\n";
  const fs::path out = root_ / "out_tasks_bad";
  for (const char* cmd : {"run ", "batch "}) {
    const Result r = gazeflow(cmd + session_ + " -o " + out.string() + " --backend cpu --tasks " + tasks);
    EXPECT_EQ(r.code, 1) << cmd << r.err;
    EXPECT_NE(r.err.find(tasks + ":3: start_s"), std::string::npos) << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;  // read before the backend starts
  }
  EXPECT_FALSE(fs::exists(out));
  // A good timeline gives per-task statistics.
  const std::string good = (root_ / "tasks_good.csv").string();
  std::ofstream(good) << "label,start_s,end_s,zone\nfirst half,0,0.5,road_center\n";
  const Result ok = gazeflow("run " + session_ + " -o " + out.string() +
                             " --backend cpu --max-frames 20 --tasks " + good);
  ASSERT_EQ(ok.code, 0) << ok.err;
  const json::Value sum = summary(out);
  ASSERT_TRUE(sum.find("statistics") && sum.find("statistics")->find("tasks"));
  const auto& t = sum.find("statistics")->find("tasks")->array;
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].find("label")->string, "first half");
  EXPECT_EQ(t[0].find("frames")->number, 15);
}

TEST_F(RunCommand, BatchMatchesRunAndDedupesNames) {
  const fs::path solo = root_ / "out_solo", batch = root_ / "out_batch";
  ASSERT_EQ(gazeflow("run " + session_ + " -o " + solo.string() + " --backend cpu --max-frames 24").code, 0);
  const Result r = gazeflow("batch " + session_ + " " + session_ + "/ -o " + batch.string() +
                            " --backend cpu --max-frames 24 -j 2 --in-flight 2");
  ASSERT_EQ(r.code, 0) << r.err;
  // One graph, two sessions: identical inputs give byte-identical outputs, equal to the
  // session run alone (batching never changes a result).
  const std::string expected = slurp(solo / "poses.csv");
  EXPECT_EQ(count_lines(expected), 25);
  EXPECT_EQ(slurp(batch / "drive" / "poses.csv"), expected);
  EXPECT_EQ(slurp(batch / "drive-2" / "poses.csv"), expected);
  EXPECT_EQ(summary(batch / "drive-2").find("init_frame")->number,
            summary(solo).find("init_frame")->number);
  EXPECT_NE(r.out.find("drive-2"), std::string::npos) << r.out;
  EXPECT_EQ(count_lines(r.out), 3) << r.out;  // header + one line per session
}

// On Vulkan (lavapipe here) the sessions of a batch share one device through the pipelined
// kernel node (batches in flight, collected off the TBB workers): each session's poses.csv is
// byte-identical to the session run alone on the same device.
TEST_F(RunCommand, BatchOnVulkanMatchesRunOnVulkan) {
  const fs::path solo = root_ / "out_vk_solo", batch = root_ / "out_vk_batch";
  const Result a = gazeflow("run " + session_ + " -o " + solo.string() + " --backend vulkan --max-frames 4");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_NE(a.err.find("vulkan"), std::string::npos) << a.err;
  const Result r = gazeflow("batch " + session_ + " " + session_ + "/ -o " + batch.string() +
                            " --backend vulkan --max-frames 4 -j 2");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const std::string expected = slurp(solo / "poses.csv");
  EXPECT_EQ(count_lines(expected), 5);
  EXPECT_EQ(slurp(batch / "drive" / "poses.csv"), expected);
  EXPECT_EQ(slurp(batch / "drive-2" / "poses.csv"), expected);
  EXPECT_EQ(summary(solo).find("backend")->string, "vulkan");
}

// docs/formats.md allows left.<ext> / right.<ext> videos instead of frame folders.
TEST_F(RunCommand, RunsOnAVideoSession) {
  const fs::path d = root_ / "video_session";
  fs::create_directories(d);
  fs::copy_file(fs::path(session_) / "rig.yml", d / "rig.yml");
  for (const char* cam : {"right", "left"}) {
    cv::VideoWriter w;
    cv::Mat first = cv::imread((fs::path(session_) / cam / "000000.png").string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(first.empty());
    ASSERT_TRUE(w.open((d / (std::string(cam) + ".avi")).string(), cv::CAP_FFMPEG,
                       cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30, first.size(), false));
    for (int i = 0; i < kFrames; ++i) {
      char file[32];
      std::snprintf(file, sizeof file, "%06d.png", i);
      w.write(cv::imread((fs::path(session_) / cam / file).string(), cv::IMREAD_GRAYSCALE));
    }
  }
  const fs::path out = root_ / "out_video";
  const Result r = gazeflow("run " + d.string() + " -o " + out.string() + " --backend cpu");
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<PoseRow> rows;
  ASSERT_TRUE(read_poses_csv((out / "poses.csv").string(), &rows).ok());
  EXPECT_EQ(rows.size(), static_cast<size_t>(kFrames));
  int with_pose = 0;
  for (const auto& row : rows) with_pose += row.success;
  EXPECT_GT(with_pose, kFrames / 2) << "the tracker lost the face in the video session";
  EXPECT_GE(summary(out).find("init_frame")->number, 0);
}

TEST_F(RunCommand, MissingSessionDirectory) {
  const std::string missing = (root_ / "no_such_session").string();
  const Result r = gazeflow("run " + missing + " -o " + (root_ / "o1").string() + " --backend cpu");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  EXPECT_EQ(count_lines(r.err), 2) << r.err;  // the backend log line + one error line
}

TEST_F(RunCommand, MissingRig) {
  const std::string d = partial_session("norig", 2, -1, false);
  const Result r = gazeflow("run " + d + " -o " + (root_ / "o2").string() + " --backend cpu");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(d + "/rig.yml"), std::string::npos) << r.err;
}

TEST_F(RunCommand, LeftRightFrameCountMismatch) {
  const std::string d = partial_session("mismatch", 3, 2);
  const Result r = gazeflow("run " + d + " -o " + (root_ / "o3").string() + " --backend cpu");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(d), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("3 frames"), std::string::npos) << r.err;
}

TEST_F(RunCommand, UnwritableOutput) {
  std::ofstream(root_ / "a_file") << "not a directory";
  const std::string out = (root_ / "a_file" / "out").string();
  const Result r = gazeflow("run " + session_ + " -o " + out + " --backend cpu");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
}

TEST_F(RunCommand, ReadErrorKeepsEarlierRows) {
  const std::string d = partial_session("corrupt", 6);
  const std::string bad = d + "/right/000003.png";
  std::ofstream(bad, std::ios::trunc) << "this is not a png";
  const fs::path out = root_ / "o4";
  const Result r = gazeflow("run " + d + " -o " + out.string() + " --backend cpu");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(bad), std::string::npos) << r.err;
  EXPECT_EQ(count_lines(slurp(out / "poses.csv")), 1 + 3);
  const json::Value s = summary(out);
  ASSERT_NE(s.find("error"), nullptr);
  EXPECT_NE(s.find("error")->string.find(bad), std::string::npos);
  EXPECT_EQ(s.find("frames")->number, 3);
  // A truncated PNG: libpng's own lines used to appear next to gazeflow's error.
  std::string png = slurp(d + "/left/000002.png");
  std::ofstream(d + "/left/000002.png", std::ios::trunc | std::ios::binary) << png.substr(0, png.size() / 3);
  const Result t = gazeflow("run " + d + " -o " + out.string() + " --backend cpu");
  EXPECT_EQ(t.code, 1);
  EXPECT_NE(t.err.find(d + "/left/000002.png: unreadable image"), std::string::npos) << t.err;
  EXPECT_EQ(t.err.find("libpng"), std::string::npos) << t.err;
  EXPECT_EQ(count_lines(t.err), 2) << t.err;  // the backend log line + one error line
}

TEST_F(RunCommand, NoFaceExitsThree) {
  const fs::path d = root_ / "blank";
  fs::create_directories(d / "right");
  fs::create_directories(d / "left");
  fs::copy_file(fs::path(session_) / "rig.yml", d / "rig.yml");
  const cv::Mat first = cv::imread(session_ + "/right/000000.png", cv::IMREAD_GRAYSCALE);
  const cv::Mat grey(first.size(), CV_8UC1, cv::Scalar(90));
  for (int i = 0; i < 4; ++i) {
    char file[32];
    std::snprintf(file, sizeof file, "%06d.png", i);
    cv::imwrite((d / "right" / file).string(), grey);
    cv::imwrite((d / "left" / file).string(), grey);
  }
  const fs::path out = root_ / "o5";
  const Result r = gazeflow("run " + d.string() + " -o " + out.string() + " --backend cpu");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("no face"), std::string::npos) << r.err;
  const json::Value s = summary(out);
  EXPECT_EQ(s.find("init_frame")->number, -1);
  EXPECT_EQ(s.find("frames")->number, 4);
  EXPECT_EQ(count_lines(slurp(out / "poses.csv")), 5);
}

TEST_F(RunCommand, BatchExitIsTheWorstSession) {
  const fs::path out = root_ / "o6";
  const std::string missing = (root_ / "gone").string();
  const Result r = gazeflow("batch " + missing + " " + session_ + " -o " + out.string() +
                            " --backend cpu --max-frames 5");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(count_lines(slurp(out / "drive" / "poses.csv")), 6);
  EXPECT_FALSE(fs::exists(out / "gone"));
  EXPECT_NE(r.out.find(missing), std::string::npos) << r.out;  // the table says why
}

TEST_F(RunCommand, UsageErrors) {
  EXPECT_EQ(gazeflow("run " + session_).code, 2);  // no -o
  EXPECT_EQ(gazeflow("run -o x").code, 2);         // no session
  EXPECT_EQ(gazeflow("run " + session_ + " -o x --frobnicate 1").code, 2);
  EXPECT_EQ(gazeflow("run " + session_ + " -o x --backend gpu").code, 2);
  EXPECT_EQ(gazeflow("run " + session_ + " -o x --pose epnp").code, 2);
  EXPECT_EQ(gazeflow("batch -o x").code, 2);
  EXPECT_EQ(gazeflow("batch " + session_ + " -o x -j 0").code, 2);
  const Result help = gazeflow("run --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("exit codes"), std::string::npos);
}

}  // namespace
}  // namespace gazeflow
