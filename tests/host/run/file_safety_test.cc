// The CLI's file safety as a whole: every command (run with --export, eval, report, batch,
// a manifest batch, report --batch, slurm with a task run here and --collect, live with a
// recorded rig, calibrate, synth), and the refusals of each, run over one tree of inputs;
// afterwards, by content hash, no input file changed or vanished and nothing was written
// outside the output folder (docs/guarantees.md).
#include <gtest/gtest.h>

#include "tests/host/run/cli_fixture.h"
#include "tests/host/run/tree_snapshot.h"

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

class FileSafety : public CliFixture {};

TEST_F(FileSafety, NoCommandChangesAnInputOrWritesOutsideItsOutput) {
  const fs::path tree = root_ / "fs_tree";
  fs::create_directories(tree / "in");
  for (const char* name : {"s1", "s2"}) {
    const std::string s = partial_session("fs_tree/in/" + std::string(name), 6);
    fs::copy_file(fs::path(session_) / "truth.csv", fs::path(s) / "truth.csv");
    fs::copy_file(fs::path(session_) / "zones.yml", fs::path(s) / "zones.yml");
  }
  fs::create_directories(tree / "in" / "calib");
  for (int i = 1; i <= 4; ++i) {
    char l[32], r[32];
    std::snprintf(l, sizeof l, "left%02d.jpg", i);
    std::snprintf(r, sizeof r, "right%02d.jpg", i);
    fs::copy_file(fs::path(GAZEFLOW_OPENCV_SAMPLES) / l, tree / "in" / "calib" / l);
    fs::copy_file(fs::path(GAZEFLOW_OPENCV_SAMPLES) / r, tree / "in" / "calib" / r);
  }
  std::ofstream(tree / "in" / "sessions.txt") << "# the study\ns*\n";
  std::ofstream(tree / "in" / "tasks.csv") << "label,start_s,end_s,zone\nall,0,1,\n";
  const TreeSnapshot before = snapshot_tree(tree);
  const std::string cpu = " --backend cpu --in-flight 2";

  struct Step {
    std::string args;
    bool ok;  // expected to succeed (exit 0); else refused with a non-zero exit
  };
  const std::vector<Step> steps = {
      {"run in/s1 -o out/run --export openface --tasks in/tasks.csv" + cpu, true},
      {"eval in/s1 out/run --quiet", true},
      {"report out/run", true},
      {"batch in/s1 in/s2 -o out/batch" + cpu, true},
      {"batch --manifest in/sessions.txt -o out/mbatch" + cpu, true},
      {"report --batch out/batch --no-eval", true},
      {"slurm --manifest in/sessions.txt -o out/slurm" + cpu, true},
      {"slurm --collect out/slurm", false},  // before its tasks ran: missing, exit 1
      {"live 'in/s1?name=a' -o out/live --duration 2" + cpu, true},
      {"calibrate --left 'in/calib/left*.jpg' --right 'in/calib/right*.jpg' --board 9x6 "
       "--square 25 -o out/rig.yml",
       true},
      {"synth --scenario driving --seconds 1.5 --width 320 --height 240 --out out/synth", true},
      // Refusals: each leaves everything as it was.
      {"batch in/s1 -o in" + cpu, false},
      {"run in/s1 -o in/s1" + cpu, false},
      {"run in/s1 -o in/s1/out" + cpu, false},
      {"slurm --manifest in/sessions.txt -o in" + cpu, false},
      {"live 'in/s1?name=a' -o in/s1 --duration 1" + cpu, false},
      {"report out/run -o in/s1/report.html", false},
      {"report out/run -o in/tasks.csv", false},
      {"synth --scenario driving --seconds 1.5 --width 320 --height 240 --out in/s2", false},
      {"calibrate --left 'in/calib/left*.jpg' --right 'in/calib/right*.jpg' --board 9x6 "
       "--square 25 -o in/calib/left01.jpg",
       false},
      {"eval in/s1 in/s1", false},
  };
  for (const Step& st : steps) {
    const Result r = gazeflow_in(tree, st.args);
    if (st.ok)
      EXPECT_EQ(r.code, 0) << st.args << "\n" << r.err;
    else
      EXPECT_NE(r.code, 0) << st.args << "\n" << r.err;
    // The slurm job's two tasks, run here as Slurm would run them (after a first --collect).
    if (st.args == "slurm --collect out/slurm") {
      const std::string cmd = "cd '" + tree.string() +
                              "' && SLURM_ARRAY_TASK_ID=0 bash out/slurm/slurm/job.sbatch "
                              ">/dev/null 2>&1 && SLURM_ARRAY_TASK_ID=1 bash "
                              "out/slurm/slurm/job.sbatch >/dev/null 2>&1";
      EXPECT_EQ(std::system(cmd.c_str()), 0);
    }
  }
  EXPECT_EQ(gazeflow_in(tree, "slurm --collect out/slurm").code, 0);

  const TreeSnapshot after = snapshot_tree(tree);
  const std::vector<std::string> changes = tree_changes(before, after, {"out"});
  for (const std::string& c : changes) ADD_FAILURE() << c;
  // Every command wrote what it should have.
  for (const char* f : {"out/run/poses.csv", "out/run/openface.csv", "out/run/eval.json",
                        "out/run/report.html", "out/batch/s2/summary.json", "out/batch/report.html",
                        "out/mbatch/s1/poses.csv", "out/slurm/sessions.csv",
                        "out/live/a/poses.csv", "out/rig.yml", "out/synth/truth.csv"})
    EXPECT_TRUE(after.count(f)) << f;
}

}  // namespace
}  // namespace gazeflow
