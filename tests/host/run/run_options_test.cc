// run/batch options: parsing, errors naming the option, mapping onto TrackerOptions.
#include "host/run/run_options.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <unistd.h>

#include "host/run/session_runner.h"

namespace gazeflow {
namespace {

Status parse(const std::map<std::string, std::string>& given, RunOptions* o) {
  return parse_run_options(
      [&](const std::string& k) -> std::optional<std::string> {
        auto it = given.find(k);
        if (it == given.end()) return std::nullopt;
        return it->second;
      },
      o);
}

TEST(RunOptions, Defaults) {
  RunOptions o;
  ASSERT_TRUE(parse({}, &o).ok());
  EXPECT_EQ(o.backend, Backend::kAuto);
  EXPECT_EQ(o.pose_solver, PoseSolver::kLm);
  EXPECT_EQ(o.max_frames, -1);
  EXPECT_EQ(o.seed, 1u);
  EXPECT_EQ(o.in_flight, 4);
  EXPECT_TRUE(o.Check().ok());
}

TEST(RunOptions, ParsesAndMaps) {
  RunOptions o;
  ASSERT_TRUE(parse({{"backend", "cpu"}, {"pose", "posit"}, {"max-frames", "40"},
                     {"seed", "77"}, {"in-flight", "2"}, {"j", "3"}},
                    &o)
                  .ok());
  EXPECT_EQ(o.backend, Backend::kCpu);
  EXPECT_EQ(o.max_frames, 40);
  EXPECT_EQ(o.jobs, 3);
  const TrackerOptions t = tracker_options(o);
  EXPECT_EQ(t.seed, 77u);
  EXPECT_EQ(t.pose.camera.solver, PoseSolver::kPosit);
  EXPECT_STREQ(pose_solver_name(o.pose_solver), "posit");
  const SessionGraphOptions g = graph_options(o, 10);
  EXPECT_EQ(g.in_flight, 2);
  EXPECT_EQ(g.max_concurrent_sessions, 3);
  o.jobs = 0;
  EXPECT_LE(graph_options(o, 2).max_concurrent_sessions, 2);
  EXPECT_GE(graph_options(o, 2).max_concurrent_sessions, 1);
}

TEST(RunOptions, ErrorsNameTheOption) {
  const std::map<std::string, std::string> bad[] = {
      {{"backend", "gpu"}}, {{"pose", "epnp"}},    {{"max-frames", "0"}},
      {{"max-frames", "x"}}, {{"seed", "-1"}},     {{"in-flight", "0"}},
      {{"j", "0"}},          {{"seed", "12abc"}}};
  for (const auto& b : bad) {
    RunOptions o;
    const Status s = parse(b, &o);
    ASSERT_FALSE(s.ok()) << b.begin()->first << "=" << b.begin()->second;
    EXPECT_NE(s.message().find(b.begin()->first), std::string::npos) << s.message();
  }
}

// --tasks: parse_run_options keeps the path, load_run_tasks reads it; errors name FILE:LINE.
TEST(RunOptions, TasksFile) {
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("gazeflow_run_tasks_" + std::to_string(::getpid())))
                              .string();
  std::filesystem::create_directories(dir);
  const std::string good = dir + "/tasks.csv", bad = dir + "/bad.csv";
  std::ofstream(good) << "label,start_s,end_s,zone\nradio,1,2.5,gps\nobstacle,3,,\n";
  std::ofstream(bad) << "label,start_s,end_s,zone\nradio,1,2.5,gps\nlate,5,2,\n";

  RunOptions o;
  ASSERT_TRUE(parse({{"tasks", good}}, &o).ok());
  EXPECT_EQ(o.tasks_file, good);
  EXPECT_TRUE(o.tasks.empty());  // parsing reads no file
  ASSERT_TRUE(load_run_tasks(&o).ok());
  ASSERT_EQ(o.tasks.size(), 2u);
  EXPECT_EQ(o.tasks[0].label, "radio");
  EXPECT_DOUBLE_EQ(o.tasks[0].end_s, 2.5);
  EXPECT_TRUE(o.tasks[1].instantaneous());

  ASSERT_TRUE(parse({{"tasks", bad}}, &o).ok());
  Status s = load_run_tasks(&o);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message().rfind(bad + ":3: ", 0), 0u) << s.message();

  ASSERT_TRUE(parse({{"tasks", dir + "/none.csv"}}, &o).ok());
  s = load_run_tasks(&o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(dir + "/none.csv"), std::string::npos) << s.message();

  EXPECT_FALSE(parse({{"tasks", ""}}, &o).ok());
  ASSERT_TRUE(parse({}, &o).ok());
  EXPECT_TRUE(load_run_tasks(&o).ok());  // no --tasks: nothing to read
  std::filesystem::remove_all(dir);
}

TEST(RunOptions, WorseExit) {
  EXPECT_EQ(worse_exit(kExitOk, kExitNoFace), kExitNoFace);
  EXPECT_EQ(worse_exit(kExitNoFace, kExitBadInput), kExitBadInput);
  EXPECT_EQ(worse_exit(kExitBadInput, kExitNoFace), kExitBadInput);
  EXPECT_EQ(worse_exit(kExitOk, kExitOk), kExitOk);
}

}  // namespace
}  // namespace gazeflow
