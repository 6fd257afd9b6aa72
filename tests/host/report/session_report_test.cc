// The report's fatigue parts, from inputs made here: the closure trace with the trailing
// PERCLOS the report computes (the analytics' PerclosWindow), the driver-state strip, the
// fatigue events on the closure chart, the fatigue tables from summary.json, the batch
// overview's PERCLOS and fatigue columns; and a poses.csv without the closure and state
// columns still gives a report, without the fatigue chart.
#include "host/report/session_report.h"

#include <gtest/gtest.h>

#include <sstream>

#include "host/report/batch_report.h"

namespace gazeflow::report {
namespace {

constexpr int kRows = 900;  // 90 s at 10 fps

// 90 s at 10 fps, all with a pose. Closure 0.9 (shut) on frames 0..199, unknown on
// 300..309, 0 (open) otherwise; state alert on 0..99, drowsy on 100..199, none on 200..209
// (no analytics), unknown from 210 on.
std::vector<PoseRow> fatigue_poses(bool with_closure) {
  std::vector<PoseRow> rows(kRows);
  for (int i = 0; i < kRows; ++i) {
    PoseRow& r = rows[i];
    r.frame = i;
    r.time_s = i / 10.0;
    r.success = true;
    r.yaw_deg = r.pitch_deg = r.roll_deg = 0;
    r.n_inliers = 50;
    if (!with_closure) continue;  // what read_poses_csv gives for a file without the columns
    r.closure = i < 200 ? 0.9 : i >= 300 && i < 310 ? kNoValue : 0.0;
    r.state = i < 100 ? "alert" : i < 200 ? "drowsy" : i < 210 ? "" : "unknown";
  }
  return rows;
}

// statistics.fatigue as gazeflow run writes it (docs/formats.md), with values to find again.
constexpr const char* kSummary = R"json({
  "session": "s", "frames": 900, "frames_with_pose": 900, "init_frame": 0, "perclos": 0.2247,
  "statistics": {
    "duration_s": 90, "prc": 0.5,
    "event_counts": {"blink": 7, "microsleep": 1, "sleep": 2, "nod": 3, "unresponsive": 4,
                     "perclos_high": 5},
    "fatigue": {
      "perclos": 0.2247, "perclos_p70": 0.3131, "closure_mean": 0.2022,
      "perclos_window_max": 0.339, "closure_known_frames": 890,
      "blink_parameters": {"count": 7, "rate_per_min": 4.6667, "duration_mean_s": 0.2143,
                           "duration_p90_s": 0.41, "closing_mean_s": 0.0812,
                           "reopening_mean_s": 0.1234, "avr_mean_s": 0.0567, "long_share": 0.25},
      "microsleeps": 1, "sleeps": 2, "nods": 3, "unresponsive": 4, "closed_max_s": 20,
      "minutes": [{"minute": 0, "blinks": 3, "blink_rate_per_min": 3, "blink_duration_mean_s": 0.2,
                   "long_blink_share": 0.3333, "perclos": 0.339},
                  {"minute": 1, "blinks": 4, "blink_rate_per_min": 8, "blink_duration_mean_s": 0.225,
                   "long_blink_share": 0, "perclos": 0}],
      "episodes": [{"kind": "microsleep", "start_frame": 100, "start_s": 10, "end_frame": 119,
                    "end_s": 12, "value": 2, "head_drop_deg": 4.26},
                   {"kind": "unresponsive", "start_frame": 400, "start_s": 40, "end_frame": 449,
                    "end_s": 45, "value": 5, "head_drop_deg": null}]},
    "tasks": [{"label": "merge", "start_s": 0, "end_s": 30, "prc": 0.4,
               "fatigue": {"perclos": 0.6667, "blink_parameters": {"count": 2}, "microsleeps": 1,
                           "sleeps": 0, "nods": 1, "unresponsive": 0}}]}})json";

SessionInputs inputs(bool with_closure, bool with_fatigue_summary) {
  SessionInputs in;
  in.out_dir = "/out";
  std::string summary = kSummary;
  if (!with_fatigue_summary)  // a summary.json written before gazeflow measured fatigue
    summary = R"({"session": "s", "frames": 900, "frames_with_pose": 900, "init_frame": 0,
                  "statistics": {"duration_s": 90, "prc": 0.5, "event_counts": {"blink": 7}}})";
  EXPECT_TRUE(json::parse(summary, &in.summary).ok());
  in.poses = fatigue_poses(with_closure);
  in.frame_period_s = 0.1;
  in.have_events = true;
  auto event = [](int a, int b, const char* kind, double value) {
    Event e;
    e.start_frame = a, e.start_s = a / 10.0, e.end_frame = b, e.end_s = (b + 1) / 10.0;
    e.kind = kind, e.value = value;
    return e;
  };
  in.events = {event(50, 52, "blink", 0.3), event(100, 119, "microsleep", 2),
               event(90, 130, "nod", 21.5), event(600, 700, "perclos_high", 0.339)};
  in.eval_note = "no evaluation";
  return in;
}

std::vector<std::vector<std::string>> csv_rows(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string c;
    std::istringstream l(line);
    while (std::getline(l, c, ',')) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

const Section* section(const Page& p, const std::string& id) {
  for (const Section& s : p.sections)
    if (s.id == id) return &s;
  return nullptr;
}
std::string html_of(const Section& s) {
  std::string h;
  for (const Block& b : s.blocks) h += b.kind == Block::Kind::kHtml ? b.content : "[chart " + b.content + "]";
  return h;
}

TEST(FatigueReport, ClosureTraceCarriesTheTrailingPerclos) {
  const Page p = session_page(inputs(true, true));
  ASSERT_TRUE(p.datasets.count("frames"));
  const auto rows = csv_rows(p.datasets.at("frames").csv());
  ASSERT_EQ(rows.size(), kRows + 1u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"t", "yaw", "pitch", "roll", "inliers", "closure",
                                               "perclos", "perclos_start"}));
  auto at = [&](int frame) { return rows[frame + 1]; };
  // Frame 9 (1 s): everything so far shut; the 60 s window is not spanned yet.
  EXPECT_EQ(at(9)[5], "0.9");
  EXPECT_EQ(at(9)[6], "");
  EXPECT_EQ(at(9)[7], "1");
  // Frame 399 (40 s): 200 shut of the 390 known since the start.
  EXPECT_EQ(at(399)[7], CsvDataset::num(200.0 / 390, 4));
  EXPECT_EQ(at(305)[5], "");  // unknown closure: a gap in the line
  // Frame 599 (the window [0, 60 s) is spanned): 200 shut of 590 known, judged from here on;
  // the since-the-start line stops.
  EXPECT_EQ(at(598)[6], "");
  EXPECT_EQ(at(599)[6], CsvDataset::num(200.0 / 590, 4));
  EXPECT_EQ(at(599)[7], "");
  // Frame 699: the window [10, 70 s) holds frames 100..699, 100 shut of 590 known.
  EXPECT_EQ(at(699)[6], CsvDataset::num(100.0 / 590, 4));
  // Frame 799: [20, 80 s), none shut.
  EXPECT_EQ(at(799)[6], "0");
  EXPECT_EQ(at(899)[5], "0");
}

TEST(FatigueReport, StateStripEventsAndTables) {
  const Page p = session_page(inputs(true, true));
  const Section* s = section(p, "fatigue");
  ASSERT_NE(s, nullptr);
  const std::string h = html_of(*s);
  EXPECT_NE(h.find("[chart fatigue]"), std::string::npos) << h;
  ASSERT_TRUE(p.charts.contains("fatigue"));
  // The state strip, the closure chart and the event lanes, on one time axis.
  EXPECT_EQ(p.charts["fatigue"]["vconcat"].size(), 3u) << p.charts["fatigue"].dump();
  EXPECT_EQ(p.datasets.at("driver_state").csv(),
            "start,end,state\n0,10,alert\n10,20,drowsy\n21,90,unknown\n");
  // The fatigue kinds only: the blink stays in the events section.
  EXPECT_EQ(p.datasets.at("fatigue_events").csv(),
            "start,end,kind,value\n10,12,microsleep,2\n9,13.1,nod,21.5\n60,70.1,perclos_high,0.339\n");

  auto has = [&](const std::string& fragment) {
    EXPECT_NE(h.find(fragment), std::string::npos) << fragment << "\n" << h;
  };
  auto num = [](const std::string& v) { return "<td class=\"num\">" + v + "</td>"; };
  // Session: P80, P70, mean closure, highest window, longest closure, the counts.
  has(num("22.5 %") + num("31.3 %") + num("0.20") + num("33.9 %") + num("20.00") + num("1") +
      num("2") + num("3") + num("4") + num("5") + "</tr>");
  // Blink parameters.
  has(num("7") + num("4.7") + num("0.214") + num("0.410") + num("0.081") + num("0.123") +
      num("0.057") + num("25.0 %") + "</tr>");
  // Per minute.
  has(num("0") + num("3") + num("3.0") + num("0.200") + num("33.3 %") + num("33.9 %") + "</tr>");
  has(num("1") + num("4") + num("8.0") + num("0.225") + num("0.0 %") + num("0.0 %") + "</tr>");
  // Per task, and the episodes (no head drop for unresponsive).
  has("<td>merge</td>" + num("66.7 %") + num("2") + num("1") + num("0") + num("1") + num("0"));
  has("<td>microsleep</td>" + num("10.00") + num("12.00") + num("2.00") + num("4.3"));
  has("<td>unresponsive</td>" + num("40.00") + num("45.00") + num("5.00") + num("–"));

  std::string html;
  ASSERT_TRUE(render_page(p, &html).ok());
  EXPECT_NE(html.find("<div class=\"chart\" data-chart=\"fatigue\"></div>"), std::string::npos);
  EXPECT_NE(html.find("\"driver_state\":{\"csv\""), std::string::npos);
  EXPECT_NE(html.find("\"fatigue_events\":{\"csv\""), std::string::npos);
}

TEST(FatigueReport, OlderPosesWithoutClosureGiveAReportWithoutTheFatigueChart) {
  for (bool fatigue_summary : {false, true}) {
    SCOPED_TRACE(fatigue_summary ? "with fatigue statistics" : "older summary.json");
    SessionInputs in = inputs(false, fatigue_summary);
    if (!fatigue_summary) in.events.resize(1);  // the blink only
    const Page p = session_page(in);
    EXPECT_EQ(p.datasets.at("frames").csv().substr(0, 28), "t,yaw,pitch,roll,inliers\n0,0");
    EXPECT_FALSE(p.charts.contains("fatigue"));
    EXPECT_FALSE(p.datasets.count("driver_state"));
    EXPECT_FALSE(p.datasets.count("fatigue_events"));
    const Section* s = section(p, "fatigue");
    ASSERT_NE(s, nullptr);
    const std::string h = html_of(*s);
    EXPECT_EQ(h.find("[chart"), std::string::npos) << h;
    EXPECT_NE(h.find("no <code>closure</code> and <code>state</code>"), std::string::npos) << h;
    // Statistics written by a newer run still show, without a chart.
    EXPECT_EQ(h.find("<td class=\"num\">22.5 %</td>") != std::string::npos, fatigue_summary) << h;
    std::string html;
    ASSERT_TRUE(render_page(p, &html).ok());
    EXPECT_EQ(html.find("data-chart=\"fatigue\""), std::string::npos);
  }
}

TEST(FatigueReport, BatchOverviewHasPerclosAndFatigueCounts) {
  std::vector<BatchSession> sessions(2);
  sessions[0].entry.name = "drowsy";
  sessions[0].entry.status = "done";
  sessions[0].entry.has_summary = true;
  sessions[0].entry.frames = sessions[0].entry.frames_with_pose = 900;
  sessions[0].have_summary = true;
  ASSERT_TRUE(json::parse(kSummary, &sessions[0].summary).ok());
  sessions[1].entry.name = "broken";
  sessions[1].entry.status = "failed";
  sessions[1].entry.error = "no such session";
  const Page p = batch_page("/root", sessions);
  const std::string h = html_of(p.sections.at(0));
  EXPECT_NE(h.find("<th>PERCLOS (%)</th><th>microsleeps</th><th>sleeps</th><th>nods</th>"
                   "<th>unresponsive</th>"),
            std::string::npos) << h;
  // PERCLOS 22.5 %, microsleeps 1, sleeps 2, nods 3, unresponsive 4; then 22 events in all.
  EXPECT_NE(h.find("<td class=\"num\">22.5</td><td class=\"num\">1</td><td class=\"num\">2</td>"
                   "<td class=\"num\">3</td><td class=\"num\">4</td><td class=\"num\">22</td>"),
            std::string::npos) << h;
  EXPECT_NE(h.find("<td class=\"num\">–</td><td class=\"num\">–</td><td class=\"num\">–</td>"
                   "<td class=\"num\">–</td><td class=\"num\">–</td><td class=\"num\">–</td>"
                   "<td>no such session</td>"),
            std::string::npos) << h;
  EXPECT_TRUE(p.charts.contains("batch_perclos"));
  EXPECT_EQ(p.datasets.at("sessions").csv(), "name,prc,fps,perclos\ndrowsy,50,0,22.47\nbroken,,,\n");
  std::string html;
  ASSERT_TRUE(render_page(p, &html).ok());
}

}  // namespace
}  // namespace gazeflow::report
