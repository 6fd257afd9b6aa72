// `gazeflow report` on simulated runs: the page draws every chart in headless Chromium with no
// console error and no request beyond its own file; errors name the file and keep an earlier
// report; --batch writes an overview linked to each session's report.
#include <gtest/gtest.h>

#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/host/run/cli_fixture.h"

namespace gazeflow {
namespace {

using nlohmann::json;
using ReportCommand = CliFixture;

// What headless Chromium saw of a report (tests/host/report/web/check_report.js).
json chromium(const fs::path& html, const fs::path& shot, const fs::path& log) {
  const std::string cmd = "NODE_PATH='" + std::string(GAZEFLOW_WEB_NODE_MODULES) + "' node '" +
                          GAZEFLOW_SOURCE_DIR + "/tests/host/report/web/check_report.js' '" +
                          html.string() + "' '" + shot.string() + "' >" + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << slurp(log);
  return json::parse(slurp(log), nullptr, false);
}

void expect_drawn(const json& j) {
  ASSERT_TRUE(j.is_object()) << j.dump();
  ASSERT_FALSE(j.contains("error")) << j.dump(2);
  EXPECT_TRUE(j["console_errors"].empty()) << j["console_errors"].dump();
  EXPECT_TRUE(j["requests"].empty()) << j["requests"].dump();  // self-contained
  EXPECT_EQ(j["state"], "drawn");
  EXPECT_GT(j["charts"].get<int>(), 0);
  EXPECT_EQ(j["drawn"], j["charts"]);
  EXPECT_EQ(j["canvases"], j["charts"]);
  EXPECT_TRUE(j["failed"].empty()) << j.dump();
}

TEST_F(ReportCommand, SessionReportDrawsEveryChartInChromium) {
  ASSERT_EQ(::access("/usr/bin/chromium", X_OK), 0) << "scripts/setup installs chromium";
  const fs::path out = root_ / "run";
  const fs::path tasks = root_ / "tasks.csv";
  std::ofstream(tasks) << "label,start_s,end_s,zone\nmerge,0.2,1.0,road_center\nmirror,1.0,1.5,mirror_left\n";
  ASSERT_EQ(gazeflow("run " + session_ + " -o " + out.string() + " --backend cpu --tasks " +
                     tasks.string()).code, 0);
  // 45 frames make no distraction or fatigue event; these, appended, give the events
  // timeline and the fatigue chart their marks.
  std::ofstream(out / "events.csv", std::ios::app)
      << "10,0.333333,12,0.433333,blink,,0.1\n20,0.666667,40,1.366667,off_road_glance,phone,0.7\n"
      << "5,0.166667,34,1.166667,microsleep,,1.0\n8,0.266667,30,1.033333,nod,,12.5\n";
  const Result r = gazeflow("report " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + (out / "report.html").string()), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "");  // the session's truth.csv was found through summary.json
  const std::string html = slurp(out / "report.html");
  EXPECT_NE(html.find("Evaluation against the ground truth"), std::string::npos);
  EXPECT_NE(html.find("<td>merge</td>"), std::string::npos);  // the task table
  EXPECT_NE(html.find("<td>mirror</td>"), std::string::npos);
  // The fatigue section: the closure chart (poses.csv has the closure column) and its table.
  EXPECT_NE(html.find("<div class=\"chart\" data-chart=\"fatigue\"></div>"), std::string::npos);
  EXPECT_NE(html.find("<th>PERCLOS (P80)</th>"), std::string::npos);
  EXPECT_NE(html.find("\"fatigue_events\":{\"csv\":\"start,end,kind,value\\n0.167,1.167,microsleep,1\\n"
                      "0.267,1.033,nod,12.5\\n\""),
            std::string::npos);
  EXPECT_NE(html.find(",closure,perclos,perclos_start\\n"), std::string::npos);

  const fs::path shot = fs::path(GAZEFLOW_BINARY).parent_path() / "report_session.png";
  const json j = chromium(out / "report.html", shot, root_ / "chromium.json");
  expect_drawn(j);
  EXPECT_EQ(j["sections"],
            json({"head", "tracking", "zones", "tasks", "events", "fatigue", "evaluation", "settings"}));
  for (const char* id : {"head", "tracking", "dwell", "prc", "events", "fatigue", "eval_rotation",
                         "eval_errors", "eval_histogram"})
    EXPECT_TRUE(std::find(j["ids"].begin(), j["ids"].end(), id) != j["ids"].end()) << id << j.dump();
  EXPECT_GT(fs::file_size(shot), 50000u);
  std::fprintf(stderr, "chromium: %s\n", j.dump().c_str());
}

// A poses.csv written before gazeflow measured fatigue ends at eye_pitch_deg: no closure, no
// state. Its report is written and drawn all the same, with no fatigue chart.
TEST_F(ReportCommand, OlderPosesWithoutClosureStillGiveAReport) {
  ASSERT_EQ(::access("/usr/bin/chromium", X_OK), 0) << "scripts/setup installs chromium";
  const fs::path out = root_ / "older";
  ASSERT_EQ(gazeflow("run " + session_ + " -o " + out.string() + " --backend cpu --max-frames 20").code, 0);
  std::istringstream in(slurp(out / "poses.csv"));
  std::string older, line;
  while (std::getline(in, line)) {
    size_t cut = 0;
    for (int i = 0; i < 25 && cut != std::string::npos; ++i) cut = line.find(',', cut + (i > 0));
    ASSERT_NE(cut, std::string::npos) << line;
    older += line.substr(0, cut) + "\n";
  }
  ASSERT_EQ(older.substr(0, older.find('\n')).substr(older.find("gaze_source")),
            "gaze_source,eye_yaw_deg,eye_pitch_deg");
  std::ofstream(out / "poses.csv", std::ios::trunc) << older;
  const Result r = gazeflow("report " + out.string() + " --no-eval");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = slurp(out / "report.html");
  EXPECT_EQ(html.find("data-chart=\"fatigue\""), std::string::npos);
  EXPECT_EQ(html.find("closure,perclos"), std::string::npos);
  EXPECT_NE(html.find("no <code>closure</code> and <code>state</code> columns"), std::string::npos);
  const json j = chromium(out / "report.html", root_ / "older.png", root_ / "chromium_older.json");
  expect_drawn(j);
  EXPECT_TRUE(std::find(j["sections"].begin(), j["sections"].end(), "fatigue") != j["sections"].end());
  EXPECT_TRUE(std::find(j["ids"].begin(), j["ids"].end(), "fatigue") == j["ids"].end()) << j.dump();
}

TEST_F(ReportCommand, WithoutTruthTheReportSaysWhy) {
  const std::string session = partial_session("notruth", 30);  // rig and frames, no truth.csv
  const fs::path out = root_ / "notruth_out";
  ASSERT_EQ(gazeflow("run " + session + " -o " + out.string() + " --backend cpu").code, 0);
  Result r = gazeflow("report " + out.string() + " -o " + (root_ / "a.html").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "gazeflow report: no evaluation: " + session + " has no truth.csv\n");
  EXPECT_NE(slurp(root_ / "a.html").find("no evaluation: " + session + " has no truth.csv"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(out / "report.html"));  // -o chose the file
  // Asked for by --session, the missing truth is an error, and so is truth of other input.
  r = gazeflow("report " + out.string() + " --session " + session);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "gazeflow report: " + session + "/truth.csv: missing\n");
  r = gazeflow("report " + out.string() + " --session " + session_);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("made from other input than " + session_), std::string::npos) << r.err;
  r = gazeflow("report " + out.string() + " --session " + session_ + " --no-eval");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // no evaluation was asked for, so there is nothing to explain
}

TEST_F(ReportCommand, BadOutputsAreOneLineErrorsAndKeepTheEarlierReport) {
  const fs::path out = root_ / "bad";
  ASSERT_EQ(gazeflow("run " + session_ + " -o " + out.string() + " --backend cpu --max-frames 20").code, 0);
  ASSERT_EQ(gazeflow("report " + out.string()).code, 0);
  const std::string before = slurp(out / "report.html");
  ASSERT_FALSE(before.empty());

  std::ofstream(out / "events.csv", std::ios::app) << "3,0.1,2,0.2,blink,,0.1\n";
  Result r = gazeflow("report " + out.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find((out / "events.csv").string() + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the event ends before it starts"), std::string::npos) << r.err;
  EXPECT_EQ(count_lines(r.err), 1);
  EXPECT_EQ(slurp(out / "report.html"), before);  // written atomically, so untouched

  const std::string poses = slurp(out / "poses.csv");
  std::ofstream(out / "poses.csv", std::ios::trunc) << poses.substr(0, poses.find('\n') + 1);
  r = gazeflow("report " + out.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("0 rows, but summary.json counts 20 frames"), std::string::npos) << r.err;

  fs::remove(out / "summary.json");
  r = gazeflow("report " + out.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find((out / "summary.json").string() + ": missing"), std::string::npos) << r.err;
  r = gazeflow("report " + (root_ / "nowhere").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "gazeflow report: " + (root_ / "nowhere").string() + ": No such file or directory\n");
  r = gazeflow("report " + (out / "poses.csv").string());
  EXPECT_EQ(r.err, "gazeflow report: " + (out / "poses.csv").string() + ": not a directory\n");
  EXPECT_EQ(slurp(out / "report.html"), before);

  EXPECT_EQ(gazeflow("report").code, 2);
  EXPECT_EQ(gazeflow("report a b").code, 2);
  EXPECT_EQ(gazeflow("report a --batch b").code, 2);
  EXPECT_EQ(gazeflow("report --batch b --session c").code, 2);
  EXPECT_EQ(gazeflow("report --help").code, 0);
}

TEST_F(ReportCommand, DemoWritesItsReport) {
  const fs::path dir = root_ / "demo";
  const Result r = gazeflow("demo --dir " + dir.string() + " --seconds 1.5 --backend cpu");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("plots: " + (dir / "out").string() + "/report.html"), std::string::npos) << r.out;
  const std::string html = slurp(dir / "out" / "report.html");
  EXPECT_NE(html.find("Evaluation against the ground truth"), std::string::npos);
  EXPECT_EQ(html.find("no evaluation"), std::string::npos);  // scored against its own session
}

TEST_F(ReportCommand, BatchOverviewLinksEachSessionsReport) {
  ASSERT_EQ(::access("/usr/bin/chromium", X_OK), 0) << "scripts/setup installs chromium";
  const std::string other = partial_session("second", 30);
  const fs::path root = root_ / "batch";
  const Result b = gazeflow("batch " + session_ + " " + other + " " + (root_ / "absent").string() +
                            " -o " + root.string() + " --backend cpu -j 2");
  ASSERT_EQ(b.code, 1) << b.err;  // the absent session fails; the other two finish
  const Result r = gazeflow("report --batch " + root.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("(2 session reports)"), std::string::npos) << r.out;
  for (const char* name : {"drive", "second"}) EXPECT_TRUE(fs::exists(root / name / "report.html")) << name;
  const std::string html = slurp(root / "report.html");
  EXPECT_NE(html.find("<a href=\"./drive/report.html\">drive</a>"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"./second/report.html\">second</a>"), std::string::npos);
  EXPECT_NE(html.find("class=\"status-failed\">failed</td>"), std::string::npos);
  EXPECT_NE(html.find("<th>PERCLOS (%)</th><th>microsleeps</th>"), std::string::npos);
  const fs::path shot = fs::path(GAZEFLOW_BINARY).parent_path() / "report_batch.png";
  const json j = chromium(root / "report.html", shot, root_ / "chromium_batch.json");
  expect_drawn(j);
  EXPECT_EQ(j["sections"][0], "sessions");
  EXPECT_EQ(j["sections"][1], "prc");  // events only where a session had one
  EXPECT_TRUE(std::find(j["ids"].begin(), j["ids"].end(), "batch_perclos") != j["ids"].end()) << j.dump();
  const json s = chromium(root / "second" / "report.html", root_ / "s.png", root_ / "chromium_s.json");
  expect_drawn(s);

  const fs::path forged = root_ / "forged";
  fs::create_directories(forged);
  std::ofstream(forged / "batch.json")
      << R"({"sessions": [{"name": "../batch/drive", "status": "done", "exit_code": 0}]})";
  const Result bad = gazeflow("report --batch " + forged.string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("session name '../batch/drive' is not a folder of"), std::string::npos) << bad.err;

  const Result missing = gazeflow("report --batch " + (root_ / "nobatch").string());
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("nobatch/batch.json: cannot open"), std::string::npos) << missing.err;
}

// A session folder named like a URL scheme, or with the URL's own delimiters in its name, is
// linked as a relative path: percent-encoded, "./" in front (quote::relative_url).
TEST_F(ReportCommand, BatchLinksOfOddNamesAreRelativePathsNotSchemes) {
  const std::string scheme = partial_session("odd_names/javascript:alert(1)", 2);
  const std::string delims = partial_session("odd_names/a b#c?d&e", 2);
  const fs::path root = root_ / "odd_batch";
  const Result b = gazeflow("batch '" + scheme + "' '" + delims + "' -o " + root.string() +
                            " --backend cpu --max-frames 2");
  ASSERT_EQ(b.code, 0) << b.err;
  const Result r = gazeflow("report --batch " + root.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = slurp(root / "report.html");
  EXPECT_NE(html.find("<a href=\"./javascript%3Aalert%281%29/report.html\">javascript:alert(1)</a>"),
            std::string::npos);
  EXPECT_NE(html.find("<a href=\"./a%20b%23c%3Fd%26e/report.html\">a b#c?d&amp;e</a>"),
            std::string::npos);
  EXPECT_EQ(html.find("href=\"javascript:"), std::string::npos);
  EXPECT_TRUE(fs::exists(root / "javascript:alert(1)" / "report.html"));
}

}  // namespace
}  // namespace gazeflow
