// Issue 12, item 2: `gazeflow slurm` against a real single-node Slurm (slurm_cluster.h): a
// 4-task array over simulator sessions, one task cancelled (scancel) mid-session, --collect
// naming it missing, the job submitted again finishing only that one, and the outputs equal
// those of one `gazeflow batch`.
#include <gtest/gtest.h>

#include "host/io/csv.h"
#include "tests/host/run/cli_fixture.h"
#include "tests/host/run/slurm_cluster.h"

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

using GazeflowSlurm = CliFixture;

std::string status_of(const fs::path& root, const std::string& name) {
  json::Value v;
  EXPECT_TRUE(json::parse_file((root / "batch.json").string(), &v).ok());
  for (const json::Value& e : v.find("sessions")->array)
    if (e.find("name")->string == name) return e.find("status")->string;
  return "";
}

TEST_F(GazeflowSlurm, AnArrayWithACancelledTaskResubmittedEqualsOneBatch) {
  if (::geteuid() != 0) GTEST_SKIP() << "slurmd runs as root only (CI runs as root)";
  testing::SlurmCluster cluster;
  ASSERT_EQ(cluster.error(), "");
  for (int i = 1; i <= 4; ++i) partial_session("slurm_in/s" + std::to_string(i), 16);
  const fs::path manifest = root_ / "slurm_in" / "sessions.txt";
  std::ofstream(manifest) << "s*\n";
  const std::string opts = " --backend cpu --in-flight 2";
  const fs::path ref = root_ / "slurm_ref", out = root_ / "slurm_out";
  ASSERT_EQ(gazeflow("batch --manifest " + manifest.string() + " -o " + ref.string() + opts).code, 0);

  const std::string submit = "slurm --manifest " + manifest.string() + " -o " + out.string() +
                             " --sessions-per-task 1 --cpus-per-task 1 --submit" + opts;
  Result r = gazeflow(submit);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string job = r.out.substr(0, r.out.find('\n'));
  ASSERT_FALSE(job.empty());
  EXPECT_NE(slurp(out / "slurm" / "job.sbatch").find("#SBATCH --array=0-3"), std::string::npos);

  // Task 1 (s2) is cancelled once it has written rows.
  bool cancelled = false;
  for (int i = 0; i < 6000 && !cancelled; ++i) {
    if (count_lines(slurp(out / ".partial" / "s2" / "poses.csv")) >= 4)
      cancelled = testing::SlurmCluster::sh("scancel " + job + "_1");
    else if (fs::exists(out / "s2" / "summary.json"))
      break;
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(cancelled) << "task 1 finished before it could be cancelled";
  ASSERT_TRUE(cluster.wait_done(job, 180)) << cluster.queue();
  EXPECT_FALSE(fs::exists(out / "s2")) << "a cancelled session is visible as an output";

  r = gazeflow("slurm --collect " + out.string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(status_of(out, "s1"), "done");
  // scancel sends SIGTERM: the task stops its session and reports it interrupted.
  EXPECT_EQ(status_of(out, "s2"), "interrupted");
  EXPECT_EQ(status_of(out, "s4"), "done");

  r = gazeflow(submit);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string again = r.out.substr(0, r.out.find('\n'));
  ASSERT_TRUE(cluster.wait_done(again, 180)) << cluster.queue();
  r = gazeflow("slurm --collect " + out.string());
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_EQ(status_of(out, "s1"), "skipped");  // finished by the first job
  EXPECT_EQ(status_of(out, "s2"), "done");
  EXPECT_NE(slurp(out / "slurm" / "task-0.log").find("1 of 1 sessions finished already"),
            std::string::npos);
  for (const char* s : {"s1", "s2", "s3", "s4"}) {
    EXPECT_EQ(slurp(out / s / "poses.csv"), slurp(ref / s / "poses.csv")) << s;
    EXPECT_EQ(slurp(out / s / "events.csv"), slurp(ref / s / "events.csv")) << s;
  }

  // sessions.csv: one row per session, its statistics from its summary.json.
  std::ifstream csv(out / "sessions.csv");
  std::string header, row;
  ASSERT_TRUE(std::getline(csv, header));
  EXPECT_EQ(header.rfind("name,session,status,exit_code,frames,frames_with_pose,", 0), 0u);
  EXPECT_NE(header.find(",prc,eyes_off_road_s,"), std::string::npos);
  EXPECT_NE(header.find(",events_blink,"), std::string::npos);
  int rows = 0;
  while (std::getline(csv, row)) {
    ++rows;
    EXPECT_NE(row.find(",16,"), std::string::npos) << row;  // frames
  }
  EXPECT_EQ(rows, 4);
  const double prc = summary(out / "s3").find("statistics")->find("prc")->number;
  EXPECT_NE(slurp(out / "sessions.csv").find("," + csv::num(prc) + ","), std::string::npos);
}

TEST_F(GazeflowSlurm, WritesTheScriptWithoutSlurmAndChecksItsInput) {
  for (int i = 1; i <= 5; ++i) partial_session("script_in/s" + std::to_string(i), 2);
  const fs::path manifest = root_ / "script_in" / "sessions.txt";
  std::ofstream(manifest) << "s*\n";
  const fs::path out = root_ / "script_out";
  Result r = gazeflow("slurm --manifest " + manifest.string() + " -o " + out.string() +
                      " --sessions-per-task 2 --partition gpu --time 1:00:00 --max-frames 3");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string script = slurp(out / "slurm" / "job.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=0-2\n"), std::string::npos) << script;  // 5 / 2
  EXPECT_NE(script.find("#SBATCH --partition=gpu\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --time=1:00:00\n"), std::string::npos);
  EXPECT_NE(script.find("--share \"$SLURM_ARRAY_TASK_ID/3\""), std::string::npos);
  EXPECT_NE(script.find("'--max-frames' '3'"), std::string::npos);
  EXPECT_EQ(count_lines(slurp(out / "slurm" / "manifest.txt")), 6);  // comment + 5 sessions
  // Each share runs as batch would: part 2 of 3 is the last session alone.
  r = gazeflow("batch --manifest " + (out / "slurm" / "manifest.txt").string() +
               " --share 2/3 -o " + out.string() + " --batch-json " + (out / "b2.json").string() +
               " --backend cpu --max-frames 3");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "s5" / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "s4"));
  EXPECT_EQ(gazeflow("batch --manifest " + manifest.string() + " --share 3/3 -o x").code, 2);
  EXPECT_EQ(gazeflow("slurm --manifest " + manifest.string() + " -o x --backend gpu2").code, 2);
  EXPECT_EQ(gazeflow("slurm --collect " + (root_ / "nothing").string()).code, 1);
}

}  // namespace
}  // namespace gazeflow
