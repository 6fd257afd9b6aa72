// `gazeflow batch --manifest` is resumable (docs/guarantees.md "Resumable batches"). Finished
// sessions are skipped, the others run into ROOT/.partial/NAME and appear under ROOT/NAME only once
// finished, a kill -9 and the same command again give the uninterrupted outputs, ROOT/batch.json
// says how each session ended (docs/guarantees.md).
#include <gtest/gtest.h>

#include "tests/host/run/cli_fixture.h"

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

constexpr const char* kOpts = " --backend cpu --in-flight 2";

class BatchResume : public CliFixture {
 protected:
  // A manifest of `n` sessions of `frames` frames each (s1, s2, ...), as a glob.
  static std::string manifest(const std::string& name, int n, int frames) {
    const fs::path d = root_ / name;
    for (int i = 1; i <= n; ++i) partial_session(name + "_in/s" + std::to_string(i), frames);
    fs::create_directories(d);
    const fs::path m = d / "sessions.txt";
    std::ofstream(m) << "# every session of the study\n../" << name << "_in/s*\n";
    return m.string();
  }
  static std::string without_timing(const fs::path& summary) {
    std::string s = slurp(summary);
    for (const char* key : {"\"wall_s\":", "\"fps\":"}) {
      const size_t at = s.find(key);
      if (at != std::string::npos) s.erase(at, s.find('\n', at) - at);
    }
    return s;
  }
  static std::vector<std::string> statuses(const fs::path& root) {
    json::Value v;
    EXPECT_TRUE(json::parse_file((root / "batch.json").string(), &v).ok());
    std::vector<std::string> out;
    if (const json::Value* s = v.find("sessions"))
      for (const json::Value& e : s->array) out.push_back(e.find("status")->string);
    return out;
  }
};

TEST_F(BatchResume, ASecondRunSkipsFinishedSessionsUntilTheOptionsChange) {
  const std::string m = manifest("skip", 2, 8);
  const fs::path out = root_ / "skip_out";
  const std::string cmd = "batch --manifest " + m + " -o " + out.string() + kOpts;
  Result r = gazeflow(cmd);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(statuses(out), (std::vector<std::string>{"done", "done"}));
  EXPECT_FALSE(fs::exists(out / ".partial"));
  const std::string first = slurp(out / "s1" / "summary.json");

  r = gazeflow(cmd);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("2 of 2 sessions finished already"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(out / "s1" / "summary.json"), first);  // not run again: wall_s too
  EXPECT_EQ(statuses(out), (std::vector<std::string>{"skipped", "skipped"}));
  EXPECT_NE(r.out.find("skipped: finished already"), std::string::npos) << r.out;

  // Other options, a changed session, or --redo: run again.
  fs::remove(fs::path(m).parent_path().parent_path() / "skip_in" / "s2" / "right" / "000007.png");
  fs::remove(fs::path(m).parent_path().parent_path() / "skip_in" / "s2" / "left" / "000007.png");
  r = gazeflow(cmd);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(statuses(out), (std::vector<std::string>{"skipped", "done"}));
  EXPECT_EQ(summary(out / "s2").find("frames")->number, 7);
  r = gazeflow(cmd + " --seed 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(statuses(out), (std::vector<std::string>{"done", "done"}));
  r = gazeflow(cmd + " --seed 2 --redo");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(statuses(out), (std::vector<std::string>{"done", "done"}));
}

// kill -9 once the second of three sessions (-j 1) is under way: the first is finished in
// ROOT/s1, the second only in ROOT/.partial/s2. The same command again skips s1, redoes the
// others, and every output equals the uninterrupted batch's.
TEST_F(BatchResume, KillAndRerunFinishesTheBatchAsIfUninterrupted) {
  const std::string m = manifest("kill", 3, 16);
  const fs::path ref = root_ / "kill_ref", out = root_ / "kill_out";
  ASSERT_EQ(gazeflow("batch --manifest " + m + " -o " + ref.string() + kOpts + " -j 1").code, 0);
  const std::string cmd = "batch --manifest " + m + " -o " + out.string() + kOpts + " -j 1";
  const pid_t pid = spawn(cmd, "batch_kill");
  ASSERT_TRUE(wait_for_lines(out / ".partial" / "s2" / "poses.csv", 1 + 4, pid));
  ::kill(pid, SIGKILL);
  ASSERT_EQ(wait_exit(pid), -SIGKILL);
  EXPECT_TRUE(fs::exists(out / "s1" / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "s2")) << "an unfinished run is visible under ROOT/NAME";
  const std::string s1 = slurp(out / "s1" / "summary.json");

  const Result r = gazeflow(cmd);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("1 of 3 sessions finished already"), std::string::npos) << r.err;
  EXPECT_EQ(statuses(out), (std::vector<std::string>{"skipped", "done", "done"}));
  EXPECT_EQ(slurp(out / "s1" / "summary.json"), s1);
  for (const char* s : {"s1", "s2", "s3"}) {
    EXPECT_EQ(slurp(out / s / "poses.csv"), slurp(ref / s / "poses.csv")) << s;
    EXPECT_EQ(slurp(out / s / "events.csv"), slurp(ref / s / "events.csv")) << s;
    EXPECT_EQ(without_timing(out / s / "summary.json"), without_timing(ref / s / "summary.json"))
        << s;
  }
  EXPECT_FALSE(fs::exists(out / ".partial"));
}

TEST_F(BatchResume, AFailedSessionIsNamedInBatchJsonAndTheOthersFinish) {
  const std::string m = manifest("fail", 1, 6);
  std::ofstream(m, std::ios::app) << "gone\n";
  const fs::path out = root_ / "fail_out";
  const Result r = gazeflow("batch --manifest " + m + " -o " + out.string() + kOpts);
  EXPECT_EQ(r.code, 1) << r.err;
  json::Value v;
  ASSERT_TRUE(json::parse_file((out / "batch.json").string(), &v).ok());
  const auto& sessions = v.find("sessions")->array;
  ASSERT_EQ(sessions.size(), 2u);
  EXPECT_EQ(sessions[0].find("status")->string, "done");
  EXPECT_EQ(sessions[0].find("frames")->number, 6);
  EXPECT_EQ(sessions[1].find("status")->string, "failed");
  EXPECT_EQ(sessions[1].find("exit_code")->number, 1);
  EXPECT_NE(sessions[1].find("error")->string.find("gone"), std::string::npos);
  EXPECT_EQ(v.find("by_status")->find("failed")->number, 1);
}

TEST_F(BatchResume, ManifestErrorsAreBadInputNamingTheLine) {
  const fs::path m = root_ / "bad_manifest.txt";
  std::ofstream(m) << "# nothing yet\nnowhere/*\n";
  Result r = gazeflow("batch --manifest " + m.string() + " -o " + (root_ / "bad_out").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(m.string() + ":2: no session directory matches nowhere/*"),
            std::string::npos) << r.err;
  std::ofstream(m) << "# nothing\n";
  r = gazeflow("batch --manifest " + m.string() + " -o " + (root_ / "bad_out").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("names no session"), std::string::npos) << r.err;
  r = gazeflow("batch --manifest " + (root_ / "none.txt").string() + " -o x");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("none.txt: cannot open"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace gazeflow
