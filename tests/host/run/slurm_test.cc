// `gazeflow slurm` (docs/scaling.md "On a cluster") against a real single-node Slurm
// (slurm_cluster.h): a 4-task array over simulator sessions, one task cancelled (scancel)
// mid-session, --collect naming it missing, the job submitted again finishing only that one, and
// the outputs equal those of one `gazeflow batch`.
#include <gtest/gtest.h>

#include "host/io/csv.h"
#include "host/io/quote.h"
#include "host/run/batch_share.h"
#include "host/run/manifest.h"
#include "host/run/slurm_job.h"
#include "perf/fuzz/slurm_spec_input.h"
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

// A value that would leave its #SBATCH line (a newline in -o, --partition or --time) is a usage
// error: exit 2, one line naming the option, and nothing written.
TEST_F(GazeflowSlurm, RefusesValuesThatCannotGoIntoAnSbatchLine) {
  const fs::path manifest = root_ / "refuse_in" / "sessions.txt";
  fs::create_directories(manifest.parent_path());
  std::ofstream(manifest) << "s1\n";
  const fs::path out = root_ / "refuse_out";
  const std::string base = "slurm --manifest " + manifest.string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {" -o " + quote::shell(out.string() + "\ntouch /tmp/x"), "-o \""},
      {" -o " + out.string() + " --partition " + quote::shell("gpu\nrm -rf ~"), "--partition \"gpu\\nrm"},
      {" -o " + out.string() + " --time " + quote::shell("1:00:00\r"), "--time \"1:00:00\\r\""},
      {" -o " + out.string() + " --time " + quote::shell("1:00 #x"), "--time \"1:00 #x\": holds a space"},
      {" -o " + quote::shell(out.string() + "/%j"), "a '%'"},
      {" -o " + quote::shell(out.string() + " b"), "a space"},
  };
  for (const auto& [args, message] : cases) {
    const Result r = gazeflow(base + args);
    EXPECT_EQ(r.code, 2) << args << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("gazeflow slurm: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("#SBATCH line"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(out / "slurm" / "job.sbatch"));
  EXPECT_FALSE(fs::exists(out));
}

// The script of a hostile spec is valid bash (bash -n), and run with a stand-in binary it
// passes exactly the given arguments; its manifest names exactly the given sessions.
TEST_F(GazeflowSlurm, HostileSpecsGiveValidScriptsAndExactArguments) {
  const fs::path dir = root_ / "hostile";
  const fs::path bin = dir / "bin it's \"gazeflow\"";
  fs::create_directories(dir);
  // The stand-in prints each argument NUL-terminated.
  std::ofstream(bin) << "#!/bin/sh\nprintf '%s\\0' \"$0\" \"$@\"\n";
  fs::permissions(bin, fs::perms::owner_all);
  SlurmJobSpec spec;
  spec.gazeflow = bin.string();
  spec.root = (dir / "root caf\xc3\xa9(1)$x`y`").string();
  spec.root.erase(spec.root.find(' '), 1);  // ROOT has no space: it is in #SBATCH --output
  spec.sessions_per_task = 2;
  spec.cpus_per_task = 3;
  spec.partition = "gpu,batch";
  spec.time_limit = "1-00:00:00";
  spec.batch_args = {"--tasks", "/t/a\nb 'c' \"d\" $(id) `id` \\ ;|&", "--gaze", "--x", "",
                     "\xff\xfe", "*"};
  for (const char* n : {"odd[1]", "odd1", " lead", "trail ", "new\nline", "#h", "\xff", "b\\s"})
    spec.sessions.push_back((dir / "s" / n).string());
  std::string script_path;
  int tasks = 0;
  const Status w = write_slurm_job(spec, &script_path, &tasks);
  ASSERT_TRUE(w.ok()) << w.message();
  EXPECT_EQ(tasks, 4);
  const std::string q = quote::shell(script_path);
  EXPECT_EQ(std::system(("bash -n " + q).c_str()), 0) << slurp(script_path);
  const fs::path argv_file = dir / "argv";
  const int rc = std::system(("SLURM_ARRAY_TASK_ID=1 SLURM_CPUS_PER_TASK=5 bash " + q + " >" +
                              quote::shell(argv_file.string())).c_str());
  ASSERT_EQ(rc, 0) << slurp(script_path);
  std::vector<std::string> argv;
  const std::string raw = slurp(argv_file);
  for (size_t b = 0, e; (e = raw.find('\0', b)) != std::string::npos; b = e + 1)
    argv.push_back(raw.substr(b, e - b));
  const std::string sd = spec.root + "/slurm";
  std::vector<std::string> expected = {spec.gazeflow, "batch", "--manifest", sd + "/manifest.txt",
                                       "--share", "1/4", "-o", spec.root, "--batch-json",
                                       sd + "/batch-1.json", "-j", "5"};
  expected.insert(expected.end(), spec.batch_args.begin(), spec.batch_args.end());
  EXPECT_EQ(argv, expected);
  std::vector<std::string> back;
  ASSERT_TRUE(read_manifest(sd + "/manifest.txt", &back).ok());
  EXPECT_EQ(back, spec.sessions);
  // Only comments, #SBATCH lines and the two commands: no value started a line of its own.
  const std::string text = slurp(script_path);
  const std::string head = text.substr(0, text.find("\nset -eu\n"));
  std::istringstream lines(head);
  for (std::string line; std::getline(lines, line);)
    EXPECT_EQ(line[0], '#') << quote::c_escape(line);
  EXPECT_NE(text.find("#SBATCH --output=" + sd + "/task-%a.log\n"), std::string::npos);
}

// The slurm_script fuzz target checks the script's structure only; here every committed input
// of it (perf/fuzz/corpus and regressions) that makes a script goes through bash -n itself.
TEST_F(GazeflowSlurm, FuzzCorpusScriptsPassBashSyntaxCheck) {
  const fs::path fuzz = fs::path(GAZEFLOW_SOURCE_DIR) / "perf" / "fuzz";
  int scripts = 0;
  for (const char* sub : {"corpus", "regressions"}) {
    std::error_code ec;
    for (fs::directory_iterator it(fuzz / sub / "slurm_script", ec), end; !ec && it != end; it.increment(ec)) {
      const std::string bytes = slurp(it->path());
      const SlurmJobSpec spec = fuzz::slurm_input::decode(
          reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
      std::string text;
      if (!slurm_script(spec, parts_for(spec.sessions.size(), spec.sessions_per_task), &text).ok())
        continue;
      const fs::path file = root_ / "corpus_job.sbatch";
      std::ofstream(file, std::ios::binary) << text;
      EXPECT_EQ(std::system(("bash -n " + quote::shell(file.string())).c_str()), 0) << it->path();
      ++scripts;
    }
  }
  EXPECT_GE(scripts, 2);
}

}  // namespace
}  // namespace gazeflow
