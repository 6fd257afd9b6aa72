// `gazeflow run` / `batch` never leave a wrong result that looks fine (docs/guarantees.md). Killed
// and rerun runs, SIGINT / SIGTERM, a file-size limit in the middle of poses.csv, a second run into
// the same OUT, stale eval.json, and --allow-gaps (docs/guarantees.md).
#include <gtest/gtest.h>

#include <random>

#include "host/io/poses_csv.h"
#include "tests/host/run/cli_fixture.h"

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

class OutputTransaction : public CliFixture {
 protected:
  // summary.json without its two timing keys (wall_s, fps): everything else must repeat.
  static std::string summary_without_timing(const fs::path& out) {
    std::string s = slurp(out / "summary.json");
    for (const char* key : {"\"wall_s\":", "\"fps\":"}) {
      const size_t at = s.find(key);
      if (at == std::string::npos) continue;
      s.erase(at, s.find('\n', at) - at);
    }
    return s;
  }
};

constexpr const char* kOpts = " --backend cpu --max-frames 24 --in-flight 2";

// Case 1: a rerun killed with -9 over a finished output used to leave the old summary.json
// beside the new, partial poses.csv, and `eval` scored it with exit 0.
TEST_F(OutputTransaction, KilledRerunOverAFinishedOutputIsRefused) {
  const fs::path out = root_ / "killed_rerun";
  ASSERT_EQ(gazeflow("run " + session_ + " -o " + out.string() + kOpts).code, 0);
  ASSERT_EQ(gazeflow("eval " + session_ + " " + out.string() + " --quiet").code, 0);
  const pid_t pid = spawn("run " + session_ + " -o " + out.string() + kOpts, "killed_rerun");
  // The old output has 1 + 24 lines: wait for the rerun's own rows.
  ASSERT_TRUE(wait_until([&] { return !fs::exists(out / "summary.json"); }, pid));
  ASSERT_TRUE(wait_for_lines(out / "poses.csv", 1 + 3, pid, 1 + 24)) << "the rerun ended too early";
  ::kill(pid, SIGKILL);
  EXPECT_EQ(wait_exit(pid), -SIGKILL);
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "eval.json")) << "eval.json of the earlier run left behind";
  EXPECT_TRUE(fs::exists(out / ".gazeflow-run"));
  const Result r = gazeflow("eval " + session_ + " " + out.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.err.find("summary.json: missing: the run into"), std::string::npos) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
}

// SIGKILL at seeded random points of `run` and `batch`, then the same command again: the
// outputs equal an uninterrupted run byte for byte (summary.json but for wall_s and fps).
TEST_F(OutputTransaction, KillAndRerunGivesTheUninterruptedOutputs) {
  const fs::path ref = root_ / "kill_ref", ref_batch = root_ / "kill_ref_batch";
  ASSERT_EQ(gazeflow("run " + session_ + " -o " + ref.string() + kOpts).code, 0);
  ASSERT_EQ(gazeflow("batch " + session_ + " " + session_ + "/ -o " + ref_batch.string() + kOpts).code, 0);
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> rows(1, 24);  // kill once this many rows are out
  int killed = 0;
  for (int k = 0; k < 5; ++k) {
    const bool batch = k >= 3;
    const fs::path out = root_ / ("kill_" + std::to_string(k));
    const std::string cmd = batch ? "batch " + session_ + " " + session_ + "/ -o " + out.string() + kOpts
                                  : "run " + session_ + " -o " + out.string() + kOpts;
    const int at = rows(rng);
    const pid_t pid = spawn(cmd, "kill_" + std::to_string(k));
    // A batch writes into ROOT/.partial/NAME until the session is finished.
    const fs::path watched = batch ? out / ".partial" / "drive" / "poses.csv" : out / "poses.csv";
    if (wait_for_lines(watched, 1 + at, pid)) {
      ::kill(pid, SIGKILL);
      killed += wait_exit(pid) == -SIGKILL;
    } else {
      wait_exit(pid);  // finished before the kill point: the rerun goes over a whole output
    }
    const Result r = gazeflow(cmd);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::vector<std::pair<fs::path, fs::path>> dirs =
        batch ? std::vector<std::pair<fs::path, fs::path>>{{ref_batch / "drive", out / "drive"},
                                                           {ref_batch / "drive-2", out / "drive-2"}}
              : std::vector<std::pair<fs::path, fs::path>>{{ref, out}};
    for (const auto& [a, b] : dirs) {
      EXPECT_EQ(slurp(b / "poses.csv"), slurp(a / "poses.csv")) << b;
      EXPECT_EQ(slurp(b / "events.csv"), slurp(a / "events.csv")) << b;
      std::string sa = summary_without_timing(a), sb = summary_without_timing(b);
      // The session path differs by the trailing slash of the batch's second argument only.
      EXPECT_EQ(sb, sa) << b;
      EXPECT_FALSE(fs::exists(b / ".gazeflow-run")) << b;
    }
  }
  EXPECT_GE(killed, 3) << "too few runs were killed mid-way to test anything";
}

// SIGINT / SIGTERM: the rows in flight are finished, summary.json says "interrupted", the
// exit code is 128 + signal, and eval refuses the partial output.
TEST_F(OutputTransaction, SigintAndSigtermWriteAnInterruptedSummary) {
  for (const auto& [sig, code, name] : {std::tuple{SIGINT, 130, "SIGINT"}, std::tuple{SIGTERM, 143, "SIGTERM"}}) {
    const fs::path out = root_ / (std::string("signal_") + name);
    const pid_t pid = spawn("run " + session_ + " -o " + out.string() + " --backend cpu", name);
    ASSERT_TRUE(wait_for_lines(out / "poses.csv", 1 + 2, pid)) << name;
    ::kill(pid, sig);
    EXPECT_EQ(wait_exit(pid), code) << name;
    const std::string err = slurp(root_ / (std::string(name) + ".err"));
    EXPECT_NE(err.find(std::string("interrupted by ") + name), std::string::npos) << err;
    const json::Value s = summary(out);
    ASSERT_NE(s.find("interrupted"), nullptr) << name;
    EXPECT_EQ(s.find("interrupted")->string, name);
    std::vector<PoseRow> rows;
    ASSERT_TRUE(read_poses_csv((out / "poses.csv").string(), &rows).ok());
    EXPECT_EQ(s.find("frames")->number, static_cast<double>(rows.size()));
    EXPECT_LT(rows.size(), static_cast<size_t>(kFrames)) << "the signal did not stop the run";
    for (size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(rows[i].frame, static_cast<int>(i));
    const Result e = gazeflow("eval " + session_ + " " + out.string());
    EXPECT_EQ(e.code, 1);
    EXPECT_NE(e.err.find("interrupted"), std::string::npos) << e.err;
  }
}

// Case 4: on a full disk poses.csv used to end in the middle of a row and the error named
// summary.json. A file-size limit (ulimit -f) makes the write fail part-way into a row.
TEST_F(OutputTransaction, AFailedWriteKeepsWholeRowsAndNamesPosesCsv) {
  const fs::path out = root_ / "fsize";
  const std::string cmd = "bash -c 'ulimit -f 3; exec " + std::string(GAZEFLOW_BINARY) + " run " +
                          session_ + " -o " + out.string() + " --backend cpu' >" +
                          (root_ / "fsize.out").string() + " 2>" + (root_ / "fsize.err").string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal (SIGXFSZ not handled?)";
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string err = slurp(root_ / "fsize.err");
  EXPECT_NE(err.find((out / "poses.csv").string() + ": write failed: File too large"), std::string::npos) << err;
  const std::string csv = slurp(out / "poses.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n') << "poses.csv ends in the middle of a row";
  EXPECT_LE(csv.size(), 3u * 1024);
  std::vector<PoseRow> rows;
  const Status s = read_poses_csv((out / "poses.csv").string(), &rows);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_GT(rows.size(), 3u);
  EXPECT_LT(rows.size(), static_cast<size_t>(kFrames));
  // summary.json fits under the limit: it records the error and the rows kept.
  const json::Value sum = summary(out);
  ASSERT_NE(sum.find("error"), nullptr);
  EXPECT_NE(sum.find("error")->string.find("poses.csv: write failed"), std::string::npos);
  EXPECT_EQ(sum.find("frames")->number, static_cast<double>(rows.size()));
}

// A second run into an OUT that a live run is writing is refused, and does not touch it.
TEST_F(OutputTransaction, ASecondRunIntoTheSameOutIsRefused) {
  const fs::path out = root_ / "two_runs";
  const pid_t first = spawn("run " + session_ + " -o " + out.string() + kOpts, "first");
  ASSERT_TRUE(wait_for_lines(out / "poses.csv", 1 + 1, first));
  ::kill(first, SIGSTOP);  // holds the first run mid-way, whatever the machine's speed
  const Result second = gazeflow("run " + session_ + " -o " + out.string() + kOpts);
  ::kill(first, SIGCONT);
  EXPECT_EQ(second.code, 1);
  EXPECT_NE(second.err.find("another gazeflow run is writing into this directory"), std::string::npos)
      << second.err;
  EXPECT_EQ(wait_exit(first), 0);
  EXPECT_EQ(count_lines(slurp(out / "poses.csv")), 1 + 24);
  EXPECT_EQ(summary(out).find("frames")->number, 24);
}

// A rerun removes the earlier run's eval.json (it scored other poses).
TEST_F(OutputTransaction, RerunRemovesTheEarlierEvalJson) {
  const fs::path out = root_ / "stale_eval";
  ASSERT_EQ(gazeflow("run " + session_ + " -o " + out.string() + kOpts).code, 0);
  ASSERT_EQ(gazeflow("eval " + session_ + " " + out.string() + " --quiet").code, 0);
  ASSERT_TRUE(fs::exists(out / "eval.json"));
  ASSERT_EQ(gazeflow("run " + session_ + " -o " + out.string() + " --backend cpu --max-frames 12").code, 0);
  EXPECT_FALSE(fs::exists(out / "eval.json"));
  EXPECT_EQ(gazeflow("eval " + session_ + " " + out.string() + " --quiet").code, 0);
}

// Case 2's explicit form: --allow-gaps keeps every frame's number and writes success = 0
// rows for the frames missing in both cameras or in one.
TEST_F(OutputTransaction, AllowGapsWritesRowsForMissingFrames) {
  const std::string d = partial_session("gaps", 12);
  fs::remove(fs::path(d) / "right" / "000004.png");
  fs::remove(fs::path(d) / "left" / "000004.png");
  fs::remove(fs::path(d) / "left" / "000007.png");
  const fs::path out = root_ / "gaps_out";
  const Result strict = gazeflow("run " + d + " -o " + out.string() + " --backend cpu");
  EXPECT_EQ(strict.code, 1);
  EXPECT_NE(strict.err.find("frame 4 is missing"), std::string::npos) << strict.err;
  EXPECT_NE(strict.err.find("--allow-gaps"), std::string::npos) << strict.err;
  const Result r = gazeflow("run " + d + " -o " + out.string() + " --backend cpu --allow-gaps");
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<PoseRow> rows;
  ASSERT_TRUE(read_poses_csv((out / "poses.csv").string(), &rows).ok());
  ASSERT_EQ(rows.size(), 12u);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(rows[i].frame, i);
    EXPECT_NEAR(rows[i].time_s, i / 30.0, 1e-9);
  }
  EXPECT_FALSE(rows[4].success);
  EXPECT_FALSE(rows[7].success);
  EXPECT_TRUE(rows[11].success);
  const json::Value s = summary(out);
  EXPECT_EQ(s.find("missing_frames")->number, 2);
  EXPECT_EQ(s.find("frames")->number, 12);
  EXPECT_TRUE(s.find("options")->find("allow_gaps")->boolean);
}

}  // namespace
}  // namespace gazeflow
