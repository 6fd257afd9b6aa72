// Outputs never touch inputs: an output folder or file that is, holds or lies inside an input
// is a usage error (exit 2) that leaves the input as it was; session folders named like a
// batch ROOT's bookkeeping get outputs of other names; a changed frame, even at the same byte
// size, is never "finished already"; --collect verifies every output (docs/guarantees.md).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "tests/host/run/cli_fixture.h"
#include "tests/host/run/tree_snapshot.h"

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

constexpr const char* kOpts = " --backend cpu --in-flight 2";

class OutputSafety : public CliFixture {
 protected:
  // "pr/s1": a session with its truth.csv, in a folder of its own.
  static std::string session_in(const std::string& dir, const std::string& name, int frames = 6) {
    const std::string s = partial_session(dir + "/" + name, frames);
    fs::copy_file(fs::path(session_) / "truth.csv", fs::path(s) / "truth.csv",
                  fs::copy_options::overwrite_existing);
    return s;
  }
  static void expect_one_line(const Result& r) {
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
  }
  // Frame `i` of `session`'s left camera re-encoded without compression (its size then
  // depends only on the image size), with pixel (0, 0) set to `value`.
  static void rewrite_frame(const std::string& session, int i, int value) {
    char file[32];
    std::snprintf(file, sizeof file, "left/%06d.png", i);
    const std::string p = session + "/" + file;
    cv::Mat img = cv::imread(p, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(img.empty());
    img.at<uint8_t>(0, 0) = static_cast<uint8_t>(value);
    ASSERT_TRUE(cv::imwrite(p, img, {cv::IMWRITE_PNG_COMPRESSION, 0}));
  }
};

TEST_F(OutputSafety, ABatchRootHoldingItsSessionIsRefusedAndTheSessionStays) {
  const std::string s1 = session_in("pr", "s1");
  const fs::path pr = root_ / "pr";
  const TreeSnapshot before = snapshot_tree(pr);
  for (const std::string& cmd :
       {"batch " + s1 + " -o " + pr.string(), "batch " + s1 + " -o " + s1,
        "batch " + s1 + " -o " + s1 + "/out", "run " + s1 + " -o " + pr.string(),
        "run " + s1 + " -o " + s1, "run " + s1 + " -o " + s1 + "/out",
        "batch " + s1 + " -o " + (root_ / "elsewhere").string() + " --batch-json " + s1 + "/b.json"}) {
    const Result r = gazeflow(cmd + kOpts);
    EXPECT_EQ(r.code, 2) << cmd << "\n" << r.err;
    expect_one_line(r);
    EXPECT_NE(r.err.find("input"), std::string::npos) << r.err;
  }
  // The same through a link to the folder, and with "." from inside it.
  fs::create_directory_symlink(pr, root_ / "pr_link");
  EXPECT_EQ(gazeflow("batch " + s1 + " -o " + (root_ / "pr_link").string() + kOpts).code, 2);
  EXPECT_EQ(gazeflow("batch " + s1 + " -o " + s1 + "/../." + kOpts).code, 2);
  EXPECT_TRUE(tree_changes(before, snapshot_tree(pr)).empty());
  // A manifest over the folder, for slurm too.
  const fs::path m = root_ / "pr_manifest.txt";
  std::ofstream(m) << s1 << "\n";
  EXPECT_EQ(gazeflow("slurm --manifest " + m.string() + " -o " + pr.string() + kOpts).code, 2);
  EXPECT_EQ(gazeflow("batch --manifest " + m.string() + " -o " + pr.string() + kOpts).code, 2);
  EXPECT_EQ(gazeflow("live " + s1 + " -o " + pr.string() + " --duration 1" + kOpts).code, 2);
  const std::vector<std::string> changes = tree_changes(before, snapshot_tree(pr));
  EXPECT_TRUE(changes.empty()) << changes.front();
}

TEST_F(OutputSafety, ReportsAndSynthAndCalibrateNeverWriteOverAnInput) {
  const std::string s = session_in("rep_in", "s");
  const fs::path out = root_ / "rep_out";
  ASSERT_EQ(gazeflow("run " + s + " -o " + out.string() + kOpts).code, 0);
  std::ofstream(root_ / "notes.txt") << "mine\n";
  const TreeSnapshot before = snapshot_tree(root_ / "rep_in"), outs = snapshot_tree(out);
  for (const std::string& cmd :
       {"report " + out.string() + " -o " + s + "/report.html",
        "report " + out.string() + " -o " + (out / "poses.csv").string(),
        "report " + out.string() + " -o " + (out / "summary.json").string(),
        "report " + out.string() + " -o " + (root_ / "notes.txt").string(),
        "synth --scenario driving --seconds 1.5 --width 320 --height 240 --out " + s}) {
    const Result r = gazeflow(cmd);
    EXPECT_NE(r.code, 0) << cmd;
    EXPECT_EQ(count_lines(r.err), 1) << cmd << "\n" << r.err;
  }
  const Result cal = gazeflow("calibrate --left '" + std::string(GAZEFLOW_OPENCV_SAMPLES) +
                              "/left0[1-3].jpg' --right '" + GAZEFLOW_OPENCV_SAMPLES +
                              "/right0[1-3].jpg' --board 9x6 --square 25 -o " + s + "/truth.csv");
  EXPECT_EQ(cal.code, 2) << cal.err;
  EXPECT_EQ(slurp(root_ / "notes.txt"), "mine\n");
  EXPECT_TRUE(tree_changes(before, snapshot_tree(root_ / "rep_in")).empty());
  EXPECT_TRUE(tree_changes(outs, snapshot_tree(out)).empty());
  // Its own report is replaced, though.
  ASSERT_EQ(gazeflow("report " + out.string() + " --no-eval").code, 0);
  EXPECT_EQ(gazeflow("report " + out.string() + " --no-eval").code, 0);
}

TEST_F(OutputSafety, SessionsNamedLikeBookkeepingGetOtherOutputNames) {
  std::vector<std::string> sessions;
  for (const char* name : {".partial", "slurm", "batch.json", "report.html", "plain"})
    sessions.push_back(session_in("odd_in", name, 3));
  const fs::path out = root_ / "odd_out";
  std::string cmd = "batch";
  for (const auto& s : sessions) cmd += " '" + s + "'";
  const Result r = gazeflow(cmd + " -o " + out.string() + kOpts);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"_.partial", "_slurm", "_batch.json", "_report.html", "plain"})
    EXPECT_TRUE(fs::exists(out / name / "summary.json")) << name;
  json::Value batch;
  ASSERT_TRUE(json::parse_file((out / "batch.json").string(), &batch).ok());
  EXPECT_EQ(batch.find("sessions")->array.size(), 5u);
  EXPECT_FALSE(fs::exists(out / ".partial"));
  // The batch report over them: every session page lands in its own folder.
  const Result rep = gazeflow("report --batch " + out.string() + " --no-eval");
  EXPECT_EQ(rep.code, 0) << rep.err;
  EXPECT_TRUE(fs::exists(out / "_report.html" / "report.html"));
}

TEST_F(OutputSafety, AFrameChangedAtTheSameSizeIsRunAgain) {
  const std::string s = session_in("same_in", "s1", 6);
  rewrite_frame(s, 2, 10);
  const fs::path m = root_ / "same_in" / "sessions.txt";
  std::ofstream(m) << "s1\n";
  const fs::path out = root_ / "same_out";
  const std::string cmd = "batch --manifest " + m.string() + " -o " + out.string() + kOpts;
  ASSERT_EQ(gazeflow(cmd).code, 0);
  const auto size = fs::file_size(s + "/left/000002.png");
  rewrite_frame(s, 2, 200);
  ASSERT_EQ(fs::file_size(s + "/left/000002.png"), size);
  const Result r = gazeflow(cmd);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("finished already"), std::string::npos) << r.err;
  json::Value batch;
  ASSERT_TRUE(json::parse_file((out / "batch.json").string(), &batch).ok());
  EXPECT_EQ(batch.find("sessions")->array[0].find("status")->string, "done");
}

// A job's tasks run here by hand (the script is plain bash; Slurm sets the task id), then
// --collect: done; then the input changes or the output moves: no longer done.
TEST_F(OutputSafety, CollectVerifiesEveryOutputInsteadOfRememberingIt) {
  const std::string s1 = session_in("col_in", "s1", 4);
  const std::string s2 = session_in("col_in", "s2", 4);
  const fs::path m = root_ / "col_in" / "sessions.txt";
  std::ofstream(m) << "s1\ns2\n";
  const fs::path out = root_ / "col_out";
  ASSERT_EQ(gazeflow("slurm --manifest " + m.string() + " -o " + out.string() + " --backend cpu").code, 0);
  for (int task = 0; task < 2; ++task) {
    const std::string cmd = "SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " bash " +
                            (out / "slurm" / "job.sbatch").string() + " >/dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
  }
  Result r = gazeflow("slurm --collect " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  rewrite_frame(s1, 1, 77);  // the input changed after its task finished
  fs::rename(out / "s2", root_ / "col_moved");  // the output was moved away
  r = gazeflow("slurm --collect " + out.string());
  EXPECT_EQ(r.code, 1) << r.err;
  json::Value batch;
  ASSERT_TRUE(json::parse_file((out / "batch.json").string(), &batch).ok());
  const auto& list = batch.find("sessions")->array;
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0].find("status")->string, "stale");
  EXPECT_NE(list[0].find("error")->string.find("input"), std::string::npos);
  EXPECT_EQ(list[1].find("status")->string, "stale");
  EXPECT_EQ(slurp(out / "sessions.csv").find(",done,"), std::string::npos);
}

// ROOT/slurm of an earlier job is rewritten; a user's own folder of that name is not.
TEST_F(OutputSafety, SlurmNeverWritesOverAFolderOfTheUsersOwn) {
  const std::string s = session_in("sl_in", "s1", 3);
  const fs::path m = root_ / "sl_in" / "sessions.txt";
  std::ofstream(m) << "s1\n";
  const fs::path out = root_ / "sl_out";
  fs::create_directories(out / "slurm");
  std::ofstream(out / "slurm" / "job.sbatch") << "#!/bin/bash\n# my own job\n";
  const std::string cmd = "slurm --manifest " + m.string() + " -o " + out.string() + kOpts;
  const Result r = gazeflow(cmd);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_EQ(slurp(out / "slurm" / "job.sbatch"), "#!/bin/bash\n# my own job\n");
  EXPECT_FALSE(fs::exists(out / "slurm" / "manifest.txt"));
  fs::remove(out / "slurm" / "job.sbatch");
  ASSERT_EQ(gazeflow(cmd).code, 0);
  EXPECT_EQ(gazeflow(cmd + " --seed 3").code, 0);  // its own files: rewritten
}

// batch.json and sessions.csv of the user's own are never overwritten by batch or --collect.
TEST_F(OutputSafety, BookkeepingFilesOfTheUsersOwnAreNeverOverwritten) {
  const std::string s = session_in("bk_in", "s1", 3);
  const fs::path out = root_ / "bk_out";
  fs::create_directories(out);
  std::ofstream(out / "batch.json") << "my notes\n";
  std::ofstream(root_ / "mine.json") << "{\"mine\": 1}\n";
  Result r = gazeflow("batch " + s + " -o " + out.string() + kOpts);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  r = gazeflow("batch " + s + " -o " + out.string() + " --batch-json " +
               (root_ / "mine.json").string() + kOpts);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(slurp(out / "batch.json"), "my notes\n");
  EXPECT_EQ(slurp(root_ / "mine.json"), "{\"mine\": 1}\n");
  EXPECT_FALSE(fs::exists(out / "s1"));
  // An earlier batch.json of gazeflow's own is rewritten.
  fs::remove(out / "batch.json");
  ASSERT_EQ(gazeflow("batch " + s + " -o " + out.string() + kOpts).code, 0);
  EXPECT_EQ(gazeflow("batch " + s + " -o " + out.string() + kOpts + " --redo").code, 0);

  // --collect: a sessions.csv of the user's own in the job's ROOT stays.
  const fs::path m = root_ / "bk_in" / "sessions.txt";
  std::ofstream(m) << "s1\n";
  const fs::path job = root_ / "bk_job";
  ASSERT_EQ(gazeflow("slurm --manifest " + m.string() + " -o " + job.string() + kOpts).code, 0);
  std::ofstream(job / "sessions.csv") << "subject,age\n";
  r = gazeflow("slurm --collect " + job.string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(slurp(job / "sessions.csv"), "subject,age\n");
}

}  // namespace
}  // namespace gazeflow
