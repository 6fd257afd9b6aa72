// evaluate() and `gazeflow eval` on files: eval.json keys other tools read, and one-line
// errors naming the file for malformed or missing inputs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>

#include "host/eval/evaluator.h"
#include "host/eval/run_output_check.h"
#include "host/io/json.h"
#include "tests/host/eval/eval_fixtures.h"

namespace gazeflow {
namespace {

namespace fs = std::filesystem;

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// SESSION/truth.csv and OUT/{poses.csv, summary.json} of a perfect run initialised at `init`.
struct SessionFiles {
  explicit SessionFiles(const std::string& name)
      : root(name), session(root.path() / "session"), out(root.path() / "out") {}
  testing::ScopedDir root;
  fs::path session, out;
};

std::unique_ptr<SessionFiles> write_session(const std::string& name, int frames, int init) {
  auto files = std::make_unique<SessionFiles>(name);
  SessionFiles& f = *files;
  fs::create_directories(f.session);
  fs::create_directories(f.out);
  const auto truth = testing::make_truth(frames);
  std::string t = std::string(kTruthHeader) + "\n";
  for (const auto& r : truth) t += format_truth_row(r) + "\n";
  write_text(f.session / "truth.csv", t);
  std::string p = std::string(kPosesHeader) + "," + kPosesExtraHeader + "\n";
  for (const auto& r : testing::poses_from_truth(truth, init)) p += format_pose_row(r) + "\n";
  write_text(f.out / "poses.csv", p);
  write_text(f.out / "summary.json",
             testing::run_summary_text(f.session, "\"frames\": " + std::to_string(frames) +
                                                      ", \"init_frame\": " + std::to_string(init)));
  return files;
}

TEST(EvalFiles, WritesEvalJsonWithTheKeysToolsRead) {
  const auto files = write_session("keys", 400, 7);
  const SessionFiles& f = *files;
  EvalReport report;
  const Status s = evaluate(f.session.string(), f.out.string(), &report);
  ASSERT_TRUE(s.ok()) << s.message();
  json::Value v;
  ASSERT_TRUE(json::parse_file((f.out / "eval.json").string(), &v).ok());
  EXPECT_EQ(v.find("init_frame")->number, 7);
  EXPECT_EQ(v.find("success_rate")->number, 1.0);
  const auto* geo = v.find("geodesic_deg");
  ASSERT_NE(geo, nullptr);
  for (const char* k : {"mean", "median", "p95"}) {
    ASSERT_NE(geo->find(k), nullptr) << k;
    EXPECT_NEAR(geo->find(k)->number, 0.0, 1e-5) << k;
  }
  const auto* table = v.find("table");
  ASSERT_NE(table, nullptr);
  const std::pair<const char*, std::vector<double>> expected[] = {
      {"yaw", {0.98, 1.54, 3.04, 8.54}}, {"pitch", {1.81, 4.70, 6.34}}, {"roll", {1.16, 1.75}}};
  for (const auto& [axis, thesis] : expected) {
    const auto* rows = table->find(axis);
    ASSERT_NE(rows, nullptr) << axis;
    ASSERT_EQ(rows->array.size(), thesis.size()) << axis;
    for (size_t i = 0; i < thesis.size(); ++i) {
      const auto& b = rows->array[i];
      EXPECT_EQ(b.find("thesis")->number, thesis[i]);
      ASSERT_NE(b.find("bin"), nullptr);
      ASSERT_NE(b.find("frames"), nullptr);
      ASSERT_NE(b.find("mean_abs_err"), nullptr);
    }
  }
  EXPECT_EQ(table->find("yaw")->array[0].find("bin")->string, "[0,15)");
  EXPECT_EQ(table->find("yaw")->array[3].find("bin")->string, "[45,90]");
  EXPECT_NE(v.find("translation_mm"), nullptr);
  EXPECT_EQ(v.find("lost_fraction")->number, 0.0);
  EXPECT_TRUE(v.find("zones")->is_object());
  EXPECT_TRUE(v.find("blinks")->is_object());
  for (const char* k : {"gaze", "eye_open", "distraction"})
    EXPECT_TRUE(v.find(k) && v.find(k)->is_object()) << k;
  EXPECT_NE(v.find("zones")->find("accuracy_all_frames"), nullptr);
  // Per-zone recall: the perfect run gets every eyes-open frame right.
  const auto* zones = v.find("zones");
  const auto* per_zone = zones->find("per_zone");
  ASSERT_TRUE(per_zone && per_zone->is_object());
  for (const char* zone : {"mirror_left", "mirror_right", "road_center"}) {
    const auto* z = per_zone->find(zone);
    ASSERT_NE(z, nullptr) << zone;
    EXPECT_GT(z->find("frames")->number, 0) << zone;
    EXPECT_EQ(z->find("recall")->number, 1.0) << zone;
    EXPECT_EQ(z->find("precision")->number, 1.0) << zone;
  }
  EXPECT_EQ(per_zone->find("(none)"), nullptr);
  EXPECT_EQ(zones->find("min_recall")->number, 1.0);
  ASSERT_NE(zones->find("min_recall_zone"), nullptr);
  EXPECT_FALSE(zones->find("min_recall_zone")->string.empty());
  // The gaze split by true eye pitch, next to by_source, with p95 in both.
  const auto* gaze = v.find("gaze");
  for (const char* k : {"frames", "mean_deg", "median_deg", "p90_deg", "p95_deg"})
    EXPECT_NE(gaze->find(k), nullptr) << k;
  ASSERT_NE(gaze->find("by_source")->find("eyes"), nullptr);
  EXPECT_NE(gaze->find("by_source")->find("eyes")->find("p95_deg"), nullptr);
  const auto* vertical = gaze->find("by_vertical");
  ASSERT_TRUE(vertical && vertical->is_object());
  double split = 0;
  for (const char* dir : {"down", "level", "up"}) {
    const auto* d = vertical->find(dir);
    ASSERT_NE(d, nullptr) << dir;
    for (const char* k : {"frames", "mean_deg", "median_deg", "p90_deg", "p95_deg"})
      EXPECT_NE(d->find(k), nullptr) << dir << " " << k;
    split += d->find("frames")->number;
  }
  EXPECT_EQ(split, gaze->find("frames")->number);  // every scored frame has a true eye pitch
  EXPECT_EQ(v.find("frames")->find("after_init")->number, 393);
}

TEST(EvalFiles, MalformedPosesNamesTheLine) {
  const auto files = write_session("malformed", 50, 0);
  const SessionFiles& f = *files;
  std::string text = read_text(f.out / "poses.csv");
  // Corrupt the yaw of the 4th data row (line 5 of the file).
  size_t pos = 0;
  for (int line = 1; line < 5; ++line) pos = text.find('\n', pos) + 1;
  size_t field = pos;
  for (int c = 0; c < 4; ++c) field = text.find(',', field) + 1;
  text.insert(field, "x");
  write_text(f.out / "poses.csv", text);
  EvalReport report;
  const Status s = evaluate(f.session.string(), f.out.string(), &report);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("poses.csv:5:"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("yaw_deg"), std::string::npos) << s.message();
  EXPECT_EQ(s.message().find('\n'), std::string::npos);
  EXPECT_FALSE(fs::exists(f.out / "eval.json"));
}

TEST(EvalFiles, MissingSummaryIsAnError) {
  const auto files = write_session("nosummary", 30, 0);
  const SessionFiles& f = *files;
  fs::remove(f.out / "summary.json");
  EvalReport report;
  const Status s = evaluate(f.session.string(), f.out.string(), &report);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), (f.out / "summary.json").string() + ": cannot open");
}

TEST(EvalFiles, SummaryWithoutInitFrameIsAnError) {
  const auto files = write_session("noinit", 30, 0);
  const SessionFiles& f = *files;
  auto summary = [&](const std::string& members) {
    write_text(f.out / "summary.json", testing::run_summary_text(f.session, members));
  };
  summary("\"frames\": 30");
  EvalReport report;
  Status s = evaluate(f.session.string(), f.out.string(), &report);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("missing key 'init_frame'"), std::string::npos) << s.message();
  summary("\"frames\": 30, \"init_frame\": \"three\"");
  s = evaluate(f.session.string(), f.out.string(), &report);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("summary.json: 'init_frame' is a string, not a frame number or -1"),
            std::string::npos)
      << s.message();
  write_text(f.out / "summary.json", "{\"init_frame\": 3");
  s = evaluate(f.session.string(), f.out.string(), &report);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("summary.json: JSON error"), std::string::npos) << s.message();
}

// A hand-edited summary.json: every number tools read back must be in its range, and the
// error names the file, the key and the value (never a cast of 1e300 to int).
TEST(EvalFiles, SummaryNumbersOutOfRangeAreRefused) {
  const auto files = write_session("outofrange", 30, 0);
  const SessionFiles& f = *files;
  const std::string path = (f.out / "summary.json").string();
  auto refused = [&](const std::string& members, const std::string& expected) {
    write_text(f.out / "summary.json", testing::run_summary_text(f.session, members));
    EvalReport report;
    const Status s = evaluate(f.session.string(), f.out.string(), &report);
    ASSERT_FALSE(s.ok()) << members;
    EXPECT_EQ(s.message(), path + ": " + expected);
  };
  refused("\"frames\": 1e300, \"init_frame\": 0", "'frames' is 1e+300, not a frame count");
  refused("\"frames\": 2147483648, \"init_frame\": 0",
          "'frames' is 2147483648, not a frame count");
  refused("\"frames\": 30.5, \"init_frame\": 0", "'frames' is 30.5, not a frame count");
  refused("\"frames\": 30, \"init_frame\": -1e300", "'init_frame' is -1e+300, not a frame number or -1");
  refused("\"frames\": 30, \"init_frame\": -2", "'init_frame' is -2, not a frame number or -1");
  refused("\"frames\": 30, \"init_frame\": 0, \"frames_with_pose\": -3",
          "'frames_with_pose' is -3, not a count");
  refused("\"frames\": 30, \"init_frame\": 0, \"losses\": 1e10", "'losses' is 1e+10, not a count");
  refused("\"frames\": 30, \"init_frame\": 0, \"wall_s\": -1", "'wall_s' is -1, not a time in seconds");
  refused("\"frames\": 30, \"init_frame\": 0, \"fps\": \"fast\"", "'fps' is a string, not a rate");
  refused("\"init_frame\": 0", "missing key 'frames'");
  // At their limits, in range: scored (here refused only for the rows, not the numbers).
  write_text(f.out / "summary.json",
             testing::run_summary_text(f.session, "\"frames\": 30, \"init_frame\": 0, \"fps\": null, "
                                                  "\"wall_s\": 0, \"frames_with_pose\": 2147483647"));
  EvalReport report;
  const Status ok = evaluate(f.session.string(), f.out.string(), &report);
  EXPECT_TRUE(ok.ok()) << ok.message();
  // The report's reader (load_session_inputs) checks the same numbers, present or not.
  json::Value doc;
  ASSERT_TRUE(json::parse(R"({"init_frame": 1e300})", &doc).ok());
  EXPECT_EQ(check_summary_numbers(doc, "OUT/summary.json").message(),
            "OUT/summary.json: 'init_frame' is 1e+300, not a frame number or -1");
  ASSERT_TRUE(json::parse(R"({"statistics": {"event_counts": {"blink": 3, "yawn": 1e300}}})", &doc).ok());
  EXPECT_EQ(check_summary_numbers(doc, "OUT/summary.json").message(),
            "OUT/summary.json: statistics: event_counts: 'yawn' is 1e+300, not a count");
  ASSERT_TRUE(json::parse(R"({"statistics": {"blinks": -4}})", &doc).ok());
  EXPECT_EQ(check_summary_numbers(doc, "OUT/summary.json").message(),
            "OUT/summary.json: statistics: 'blinks' is -4, not a count");
  ASSERT_TRUE(json::parse(R"({"init_frame": null, "interrupted": "SIGINT"})", &doc).ok());
  EXPECT_TRUE(check_summary_numbers(doc, "OUT/summary.json").ok());
}

TEST(EvalFiles, NullInitFrameScoresAsNoModel) {
  const auto files = write_session("nullinit", 30, 0);
  const SessionFiles& f = *files;
  write_text(f.out / "summary.json",
             testing::run_summary_text(f.session, "\"frames\": 30, \"init_frame\": null"));
  EvalReport report;
  const Status s = evaluate(f.session.string(), f.out.string(), &report);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(report.init_frame, -1);
  EXPECT_EQ(report.success_rate, 0.0);
}

TEST(EvalFiles, MissingTruthIsAnError) {
  const auto files = write_session("notruth", 30, 0);
  const SessionFiles& f = *files;
  fs::remove(f.session / "truth.csv");
  EvalReport report;
  const Status s = evaluate(f.session.string(), f.out.string(), &report);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), (f.session / "truth.csv").string() + ": cannot open");
}

// docs/guarantees.md "What readers refuse": an OUT that is not one complete run of SESSION's
// current input is refused with a message saying what is wrong, never scored.
TEST(EvalFiles, IncompleteOrStaleOutputIsRefused) {
  const auto files = write_session("stale", 30, 0);
  const SessionFiles& f = *files;
  EvalReport report;
  auto refused = [&](const std::string& expected) {
    const Status s = evaluate(f.session.string(), f.out.string(), &report);
    EXPECT_FALSE(s.ok()) << expected;
    EXPECT_NE(s.message().find(expected), std::string::npos) << s.message();
    EXPECT_EQ(s.message().find('\n'), std::string::npos);
    EXPECT_FALSE(fs::exists(f.out / "eval.json"));
  };
  auto summary = [&](const std::string& members) {
    write_text(f.out / "summary.json", testing::run_summary_text(f.session, members));
  };
  // A run killed after it removed the old summary: the marker is still there.
  fs::remove(f.out / "summary.json");
  write_text(f.out / ".gazeflow-run", "gazeflow run in progress, pid 1\n");
  refused("did not finish");
  fs::remove(f.out / ".gazeflow-run");
  summary("\"frames\": 30, \"init_frame\": 0, \"interrupted\": \"SIGINT\"");
  refused("interrupted (SIGINT)");
  summary("\"frames\": 30, \"init_frame\": 0, \"error\": \"x.png: unreadable image\"");
  refused("stopped on an error (x.png: unreadable image)");
  // The old summary of a longer run beside a shorter poses.csv.
  summary("\"frames\": 60, \"init_frame\": 0");
  refused("has 30 rows but summary.json says 60 frames");
  // A summary from before the session's rig.yml changed.
  summary("\"frames\": 30, \"init_frame\": 0");
  write_text(f.session / "rig.yml", "%YAML:1.0\nchanged: 1\n");
  refused("made from other input than");
  write_text(f.out / "summary.json", "{\"frames\": 30, \"init_frame\": 0}\n");
  refused("no input fingerprint");
  // And the same OUT once consistent again is scored.
  summary("\"frames\": 30, \"init_frame\": 0");
  const Status ok = evaluate(f.session.string(), f.out.string(), &report);
  EXPECT_TRUE(ok.ok()) << ok.message();
}

int run(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string(GAZEFLOW_BINARY) + " " + args + " >" + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(EvalCli, PrintsTableAndWritesJson) {
  const auto files = write_session("cli", 200, 3);
  const SessionFiles& f = *files;
  const fs::path log = f.out.parent_path() / "log.txt";
  ASSERT_EQ(run("eval " + f.session.string() + " " + f.out.string(), log), 0) << read_text(log);
  const std::string out = read_text(log);
  EXPECT_NE(out.find("thesis"), std::string::npos) << out;
  EXPECT_NE(out.find("[45,90]"), std::string::npos) << out;
  EXPECT_NE(out.find("gaze direction error"), std::string::npos) << out;
  EXPECT_NE(out.find("eyes open and a true zone"), std::string::npos) << out;
  EXPECT_NE(out.find("  recall  road_center "), std::string::npos) << out;
  EXPECT_NE(out.find("precision 100.0%"), std::string::npos) << out;
  EXPECT_NE(out.find("  pitch level mean"), std::string::npos) << out;
  EXPECT_NE(out.find("off_road_glance"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(f.out / "eval.json"));
}

TEST(EvalCli, BadInputExitsNonZeroWithOneLine) {
  const auto files = write_session("clibad", 20, 0);
  const SessionFiles& f = *files;
  fs::remove(f.out / "poses.csv");
  const fs::path log = f.out.parent_path() / "log.txt";
  EXPECT_EQ(run("eval " + f.session.string() + " " + f.out.string(), log), 1);
  const std::string out = read_text(log);
  EXPECT_EQ(out, "gazeflow eval: " + (f.out / "poses.csv").string() + ": cannot open\n");
  EXPECT_EQ(run("eval " + f.session.string(), log), 2);
}

}  // namespace
}  // namespace gazeflow
