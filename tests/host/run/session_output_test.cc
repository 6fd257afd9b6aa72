// SessionOutput: poses.csv header and rows (pose columns only with success), counters for
// summary.json; the progress line text.
#include "host/run/session_output.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "host/run/progress_line.h"

namespace gazeflow {
namespace {

// A fresh directory under /tmp, removed again when the test binary exits.
std::string temp_dir(const std::string& name) {
  static const std::filesystem::path root = [] {
    const auto r = std::filesystem::temp_directory_path() /
                   ("gazeflow_run_output_" + std::to_string(::getpid()));
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(std::filesystem::temp_directory_path() /
                                      ("gazeflow_run_output_" + std::to_string(::getpid())),
                                  ec);
    });
    return r;
  }();
  const auto d = root / name;
  std::filesystem::remove_all(d);
  return d.string();
}

FrameResult result(int frame, bool success, bool created = false) {
  FrameResult r;
  r.frame = frame;
  r.time_s = frame / 30.0;
  r.success = success;
  r.model_created = created;
  r.state = success ? TrackerState::kTracking : TrackerState::kLost;
  if (success) {
    r.confidence = 0.9;
    r.rotation = {1.5, -2.0, 0.25};
    r.translation_mm = {10, -20, 750};
    r.n_features = 40;
    r.n_inliers = 30;
    r.reproj_px = 0.5;
  }
  return r;
}

TEST(SessionOutput, RowsAndCounters) {
  const std::string dir = temp_dir("rows") + "/nested/out";
  SessionOutput out;
  ASSERT_TRUE(out.open(dir).ok());  // mkdir -p
  FrameResult searching;
  searching.frame = 0;
  ASSERT_TRUE(out.write(searching).ok());
  ASSERT_TRUE(out.write(result(1, true, true)).ok());
  ASSERT_TRUE(out.write(result(2, false)).ok());
  ASSERT_TRUE(out.write(result(3, true)).ok());
  EXPECT_EQ(out.frames(), 4);
  EXPECT_EQ(out.frames_with_pose(), 2);
  EXPECT_EQ(out.init_frame(), 1);
  EXPECT_DOUBLE_EQ(out.success_rate_after_init(), 2.0 / 3.0);

  std::vector<PoseRow> rows;
  ASSERT_TRUE(read_poses_csv(out.poses_path(), &rows).ok());
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_FALSE(rows[0].success);
  EXPECT_TRUE(std::isnan(rows[0].yaw_deg));
  EXPECT_TRUE(rows[1].success);
  EXPECT_DOUBLE_EQ(rows[1].yaw_deg, 1.5);
  EXPECT_DOUBLE_EQ(rows[1].roll_deg, 0.25);
  EXPECT_DOUBLE_EQ(rows[1].tz_mm, 750);
  EXPECT_EQ(rows[1].n_inliers, 30);
  EXPECT_TRUE(std::isnan(rows[1].gaze_d[0]));  // gaze columns empty for now
  EXPECT_TRUE(std::isnan(rows[2].confidence));
  std::ifstream in(out.poses_path());
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, std::string(kPosesHeader) + "," + kPosesExtraHeader);
}

TEST(SessionOutput, NoInitMeansNoRate) {
  SessionOutput out;
  ASSERT_TRUE(out.open(temp_dir("noinit")).ok());
  ASSERT_TRUE(out.write(FrameResult{}).ok());
  EXPECT_EQ(out.init_frame(), -1);
  EXPECT_TRUE(std::isnan(out.success_rate_after_init()));
}

TEST(SessionOutput, UnwritableDirectoryIsAnError) {
  const std::string base = temp_dir("file");
  std::filesystem::create_directories(base);
  std::ofstream(base + "/plain") << "x";
  SessionOutput out;
  const Status s = out.open(base + "/plain/out");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(base + "/plain/out"), std::string::npos) << s.message();
}

TEST(ProgressLine, Text) {
  ProgressLine one(stderr, false);
  const int a = one.add_session(90);
  one.start();
  one.update(a, 12, TrackerState::kTracking);
  EXPECT_NE(one.text().find("frame 12/90"), std::string::npos) << one.text();
  EXPECT_NE(one.text().find("tracking"), std::string::npos);

  ProgressLine many(stderr, false);
  const int x = many.add_session(10), y = many.add_session(-1);
  many.start();
  many.update(x, 10, TrackerState::kTracking);
  many.session_done(x);
  many.update(y, 4, TrackerState::kLost);
  const std::string t = many.text();
  EXPECT_NE(t.find("sessions 1/2 done"), std::string::npos) << t;
  EXPECT_NE(t.find("frames 14 "), std::string::npos) << t;  // total unknown: no "/N"
  EXPECT_NE(t.find("lost 1"), std::string::npos) << t;
}

TEST(ProgressLine, WritesInPlaceOnlyWhenEnabled) {
  char* buf = nullptr;
  size_t len = 0;
  std::FILE* mem = open_memstream(&buf, &len);
  {
    ProgressLine p(mem, true);
    const int s = p.add_session(5);
    p.start();
    p.update(s, 1, TrackerState::kInitialising);
    p.session_done(s);
    p.finish();
  }
  std::fclose(mem);
  const std::string written(buf, len);
  std::free(buf);
  EXPECT_EQ(written.front(), '\r');
  EXPECT_NE(written.find("frame 1/5"), std::string::npos);
  EXPECT_EQ(written.find('\n'), std::string::npos);  // rewritten in place, never scrolls

  mem = open_memstream(&buf, &len);
  {
    ProgressLine p(mem, false);
    const int s = p.add_session(5);
    p.start();
    p.update(s, 1, TrackerState::kInitialising);
    p.session_done(s);
    p.finish();
  }
  std::fclose(mem);
  EXPECT_EQ(len, 0u);
  std::free(buf);
}

// An existing folder's files of an output's names are overwritten only when an earlier
// gazeflow run wrote them.
TEST(SessionOutputDir, FilesNoRunWroteAreNeverOverwritten) {
  const std::string dir = temp_dir("foreign");
  std::filesystem::create_directories(dir);
  { std::ofstream(dir + "/events.csv") << "my,own,table\n"; }
  {
    SessionOutput out;
    const Status s = out.open(dir, AnalyticsSetup{}, 30);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("events.csv"), std::string::npos) << s.message();
  }
  std::ifstream in(dir + "/events.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "my,own,table");
  EXPECT_FALSE(std::filesystem::exists(dir + "/poses.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/.gazeflow-run"));
}

TEST(SessionOutputDir, AnEarlierRunIsReplacedAndOtherFilesStay) {
  const std::string dir = temp_dir("earlier");
  {
    SessionOutput out;
    ASSERT_TRUE(out.open(dir).ok());
    ASSERT_TRUE(out.write(result(0, true, true)).ok());
    RunSummary sum;
    ASSERT_TRUE(out.commit(sum).ok());
  }
  { std::ofstream(dir + "/notes.txt") << "mine\n"; }
  EXPECT_TRUE(check_output_dir_writable(dir).ok());
  SessionOutput again;
  ASSERT_TRUE(again.open(dir).ok());
  EXPECT_TRUE(std::filesystem::exists(dir + "/notes.txt"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/summary.json"));
}

// A link planted at an output's name is never followed: its target keeps its bytes.
TEST(SessionOutputDir, ALinkAtAnOutputNameIsNotFollowed) {
  const std::string dir = temp_dir("link");
  std::filesystem::create_directories(dir);
  const std::string target = dir + "/precious.txt";
  { std::ofstream(target) << "keep\n"; }
  for (const char* name : {"poses.csv", ".gazeflow-run"}) {
    std::filesystem::remove(dir + "/poses.csv");
    std::filesystem::remove(dir + "/.gazeflow-run");
    std::filesystem::create_symlink(target, dir + "/" + name);
    SessionOutput out;
    EXPECT_FALSE(out.open(dir).ok()) << name;
    std::ifstream in(target);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "keep") << name;
  }
}

}  // namespace
}  // namespace gazeflow
