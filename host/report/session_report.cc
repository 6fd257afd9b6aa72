// Shaping a session's outputs into the report's tables and chart datasets.
#include "host/report/session_report.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "engine/analytics/analytics_options.h"
#include "engine/analytics/perclos_window.h"
#include "host/report/charts.h"

namespace gazeflow::report {
namespace {

using Type = CsvDataset::Type;
constexpr Type kNum = Type::kNumber, kStr = Type::kString;
std::string n(double v, int d) { return CsvDataset::num(v, d); }

const json::Value* at(const json::Value* v, const char* key) { return v ? v->find(key) : nullptr; }
double number(const json::Value* v) { return v && v->is_number() ? v->number : std::nan(""); }
std::string text(const json::Value* v) {
  return v && v->type == json::Value::Type::kString ? v->string : "";
}
// A summary value as a table shows it.
std::string shown(const json::Value* v) {
  if (!v || v->is_null()) return "–";
  switch (v->type) {
    case json::Value::Type::kBool: return v->boolean ? "yes" : "no";
    case json::Value::Type::kNumber: {
      const double x = v->number;
      return x == std::floor(x) && std::fabs(x) < 1e15 ? std::to_string(static_cast<long long>(x))
                                                       : cell(x, 3);
    }
    case json::Value::Type::kString: return v->string.empty() ? "(none)" : v->string;
    default: return "…";
  }
}
std::string pct(double fraction) {
  return std::isfinite(fraction) ? cell(100 * fraction, 1) + " %" : "–";
}

// Consecutive rows with the same label, as [start, end) time segments: the end of a run is
// the time of its last row plus one frame period. Rows with an empty label make no segment.
template <class Row>
void runs(const std::vector<Row>& rows, double period, const std::function<std::string(const Row&)>& label,
          const std::function<void(double, double, const std::string&)>& emit) {
  size_t i = 0;
  while (i < rows.size()) {
    const std::string l = label(rows[i]);
    size_t j = i;
    while (j + 1 < rows.size() && label(rows[j + 1]) == l) ++j;
    if (!l.empty()) emit(rows[i].time_s, rows[j].time_s + period, l);
    i = j + 1;
  }
}

// The lid closure of poses.csv and the PERCLOS the report computes from it, per row.
struct ClosureTrace {
  bool any = false;  // some row has a known closure (poses.csv has the closure column)
  // The P80 of the trailing window, judged as the analytics judge it (PerclosWindow: once the
  // session spans the window and half its frames have a known closure); NaN before.
  std::vector<double> perclos;
  // The P80 since the first row, while the session spans less than the window (with half the
  // frames known); NaN from then on.
  std::vector<double> perclos_start;
};

ClosureTrace closure_trace(const SessionInputs& in, const AnalyticsOptions& o) {
  ClosureTrace tr;
  PerclosWindow window(o.perclos_window_s, o.perclos_min_coverage);
  const double p = in.frame_period_s, slack = std::max(1e-6, 0.5 * p);
  size_t rows = 0, known = 0, shut = 0;
  for (const PoseRow& r : in.poses) {
    const bool k = std::isfinite(r.closure);
    tr.any = tr.any || k;
    const double c = k ? r.closure : std::nan("");
    const double v = window.add(r.time_s, p, c).p80;
    tr.perclos.push_back(v);
    ++rows, known += k, shut += k && c >= 0.8;  // P80: at least 80 % closed
    const bool full = r.time_s + p - in.poses.front().time_s >= o.perclos_window_s - slack;
    tr.perclos_start.push_back(!full && known > 0 &&
                                       static_cast<double>(known) >= o.perclos_min_coverage * rows - 1e-9
                                   ? static_cast<double>(shut) / known
                                   : std::nan(""));
  }
  return tr;
}

void head_section(const SessionInputs& in, const ClosureTrace& tr, Page* p) {
  // The fatigue chart draws the closure columns from the same rows (only when there are any).
  std::vector<std::pair<std::string, Type>> cols = {
      {"t", kNum}, {"yaw", kNum}, {"pitch", kNum}, {"roll", kNum}, {"inliers", kNum}};
  if (tr.any)
    for (const char* c : {"closure", "perclos", "perclos_start"}) cols.push_back({c, kNum});
  CsvDataset frames(cols);
  for (size_t i = 0; i < in.poses.size(); ++i) {
    const PoseRow& r = in.poses[i];
    std::vector<std::string> row = {n(r.time_s, 3), n(r.yaw_deg, 2), n(r.pitch_deg, 2),
                                    n(r.roll_deg, 2), r.success ? std::to_string(r.n_inliers) : ""};
    if (tr.any) {
      row.push_back(n(r.closure, 3));
      row.push_back(n(tr.perclos[i], 4));
      row.push_back(n(tr.perclos_start[i], 4));
    }
    frames.add_row(row);
  }
  p->datasets["frames"] = std::move(frames);
  p->charts["head"] = charts::head_rotation();
  Section s{"head", "Head rotation", {}};
  s.html("<p class=\"note\">Relative to the pose at model creation (frame " +
         escape(shown(in.summary.find("init_frame"))) +
         "), R = Ry(yaw)·Rx(pitch)·Rz(roll). Gaps are frames without a pose.</p>");
  s.chart("head");
  p->sections.push_back(std::move(s));

  // -1: no model (also for null). load_session_inputs checked the range: no cast of 1e300.
  int init = -1;
  (void)json::get_int(in.summary, "init_frame", json::kFrameOrNone, "summary.json", &init);
  CsvDataset tracking({{"start", kNum}, {"end", kNum}, {"state", kStr}});
  runs<PoseRow>(in.poses, in.frame_period_s,
                [&](const PoseRow& r) -> std::string {
                  if (r.success) return "tracked";
                  return init < 0 || r.frame < init ? "no model yet" : "no pose";
                },
                [&](double a, double b, const std::string& l) {
                  tracking.add_row({n(a, 3), n(b, 3), l});
                });
  p->datasets["tracking"] = std::move(tracking);
  p->charts["tracking"] = charts::tracking();
  Section t{"tracking", "Tracking: success and losses", {}};
  const json::Value& sum = in.summary;
  t.html(table({"frames", "with a pose", "success after model creation", "models built",
                "losses", "re-acquired"},
               {{shown(sum.find("frames")), shown(sum.find("frames_with_pose")),
                 pct(number(sum.find("success_rate_after_init"))), shown(sum.find("models_built")),
                 shown(sum.find("losses")), shown(sum.find("reacquired"))}},
               {0, 1, 2, 3, 4, 5}));
  t.chart("tracking");
  p->sections.push_back(std::move(t));
}

void zone_section(const SessionInputs& in, Page* p) {
  CsvDataset zr({{"start", kNum}, {"end", kNum}, {"zone", kStr}, {"source", kStr}});
  runs<PoseRow>(in.poses, in.frame_period_s, [](const PoseRow& r) { return r.success ? r.zone : ""; },
                [&](double a, double b, const std::string& z) {
                  zr.add_row({n(a, 3), n(b, 3), CsvDataset::str(z), "estimate"});
                });
  const bool truth = in.have_eval && !in.eval_frames.empty();
  if (truth)
    runs<EvalFrame>(in.eval_frames, in.frame_period_s,
                    [](const EvalFrame& f) { return f.truth_zone; },
                    [&](double a, double b, const std::string& z) {
                      zr.add_row({n(a, 3), n(b, 3), CsvDataset::str(z), "truth"});
                    });
  Section s{"zones", "Gaze zones over time (thesis Fig. 7.19)", {}};
  if (zr.rows() == 0) {
    s.html("<p class=\"note\">No frame has a gaze zone (gaze off, or no gaze was estimated).</p>");
  } else {
    s.html(std::string("<p class=\"note\">The zone the gaze falls in, frame by frame") +
           (truth ? "; below, the simulator's truth." : ".") + "</p>");
    p->datasets["zone_runs"] = std::move(zr);
    p->charts["zones"] = charts::zone_timeline(truth);
    s.chart("zones");
  }
  p->sections.push_back(std::move(s));
}

void task_section(const SessionInputs& in, Page* p) {
  const json::Value* st = in.summary.find("statistics");
  Section s{"tasks", "Dwell time and PRC per task (thesis Fig. 7.22)", {}};
  if (!st) {
    s.html("<p class=\"note\">No statistics: the run had the gaze stage off.</p>");
    p->sections.push_back(std::move(s));
    return;
  }
  CsvDataset dwell({{"task", kStr}, {"zone", kStr}, {"dwell_s", kNum}});
  CsvDataset prc({{"task", kStr}, {"prc", kNum}});
  auto add = [&](const std::string& task, const json::Value* zones, const json::Value* prc_v) {
    if (zones)
      for (const json::Value& z : zones->array)
        dwell.add_row({CsvDataset::str(task), CsvDataset::str(text(z.find("zone"))),
                       n(number(z.find("dwell_s")), 3)});
    prc.add_row({CsvDataset::str(task), n(100 * number(prc_v), 2)});
  };
  add("whole session", st->find("zones"), st->find("prc"));
  std::vector<std::vector<std::string>> task_rows;
  if (const json::Value* tasks = st->find("tasks"))
    for (const json::Value& t : tasks->array) {
      const std::string label = text(t.find("label"));
      add(label, t.find("zones"), t.find("prc"));
      task_rows.push_back({label, cell(number(t.find("start_s")), 2), cell(number(t.find("end_s")), 2),
                           shown(t.find("frames")), shown(t.find("valid_frames")),
                           cell(100 * number(t.find("prc")), 1), cell(number(t.find("eyes_off_road_s")), 2),
                           text(t.find("reaction_zone")), cell(number(t.find("reaction_s")), 2)});
    }
  s.html(task_rows.empty()
             ? "<p class=\"note\">No task timeline (run with --tasks FILE for one bar per task).</p>"
             : table({"task", "start (s)", "end (s)", "frames", "valid", "PRC (%)",
                      "eyes off road (s)", "reaction zone", "reaction (s)"},
                     task_rows, {1, 2, 3, 4, 5, 6, 8}));
  std::vector<std::vector<std::string>> zone_rows;
  if (const json::Value* zones = st->find("zones"))
    for (const json::Value& z : zones->array)
      zone_rows.push_back({text(z.find("zone")), cell(number(z.find("dwell_s")), 2),
                           shown(z.find("glances")), cell(number(z.find("glance_mean_s")), 2),
                           cell(number(z.find("glance_max_s")), 2),
                           cell(number(z.find("glance_frequency_per_min")), 2)});
  s.html("<div class=\"tables\">" +
         table({"PRC", "eyes off road (s)", "blinks", "blinks per min", "eyes closed (s)"},
               {{pct(number(st->find("prc"))), cell(number(st->find("eyes_off_road_s")), 2),
                 shown(st->find("blinks")), cell(number(st->find("blink_rate_per_min")), 1),
                 cell(number(st->find("closed_s")), 2)}},
               {0, 1, 2, 3, 4}) +
         table({"zone", "dwell (s)", "glances", "mean glance (s)", "longest (s)", "glances per min"},
               zone_rows, {1, 2, 3, 4, 5}) +
         "</div>");
  p->datasets["dwell"] = std::move(dwell);
  p->datasets["prc"] = std::move(prc);
  p->charts["dwell"] = charts::dwell_per_task();
  p->charts["prc"] = charts::prc_per_task();
  s.chart("dwell").chart("prc");
  p->sections.push_back(std::move(s));
}

void events_section(const SessionInputs& in, Page* p) {
  Section s{"events", "Distraction and fatigue events", {}};
  if (!in.have_events) {
    s.html("<p class=\"note\">No events.csv: the run had the gaze stage off.</p>");
    p->sections.push_back(std::move(s));
    return;
  }
  CsvDataset ev({{"start", kNum}, {"end", kNum}, {"kind", kStr}, {"zone", kStr}, {"value", kNum}});
  std::vector<std::vector<std::string>> rows;
  for (const Event& e : in.events) {
    ev.add_row({n(e.start_s, 3), n(e.end_s, 3), e.kind, CsvDataset::str(e.zone), n(e.value, 4)});
    rows.push_back({cell(e.start_s, 2), cell(e.end_s, 2), e.kind, e.zone, cell(e.value, 3)});
  }
  std::vector<std::vector<std::string>> counts;
  if (const json::Value* c = at(in.summary.find("statistics"), "event_counts"))
    for (const char* k : event_kind::kAll) counts.push_back({k, shown(c->find(k))});
  s.html("<div class=\"tables\">" + table({"event", "completed"}, counts, {1}) +
         "<div class=\"scroll\">" +
         table({"from (s)", "to (s)", "event", "zone", "value"}, rows, {0, 1, 4}) +
         "</div></div>");
  if (ev.rows() > 0) {
    p->datasets["events"] = std::move(ev);
    p->charts["events"] = charts::events_timeline();
    s.chart("events");
  }
  p->sections.push_back(std::move(s));
}

bool is_fatigue_kind(const std::string& k) {
  for (const char* f : {event_kind::kMicrosleep, event_kind::kSleep, event_kind::kNod,
                        event_kind::kUnresponsive, event_kind::kPerclosHigh})
    if (k == f) return true;
  return false;
}

void fatigue_section(const SessionInputs& in, const ClosureTrace& tr, const AnalyticsOptions& o,
                     Page* p) {
  Section s{"fatigue", "Fatigue: lid closure, PERCLOS and driver state", {}};
  const json::Value* st = in.summary.find("statistics");
  const json::Value* f = at(st, "fatigue");
  CsvDataset states({{"start", kNum}, {"end", kNum}, {"state", kStr}});
  runs<PoseRow>(in.poses, in.frame_period_s, [](const PoseRow& r) { return r.state; },
                [&](double a, double b, const std::string& l) {
                  states.add_row({n(a, 3), n(b, 3), CsvDataset::str(l)});
                });
  if (!tr.any && states.rows() == 0 && !f) {
    s.html("<p class=\"note\">No lid closure and no driver state: this poses.csv has no "
           "<code>closure</code> and <code>state</code> columns (written before gazeflow measured "
           "fatigue, or the eyes were never measured), and summary.json has no fatigue "
           "statistics.</p>");
    p->sections.push_back(std::move(s));
    return;
  }
  CsvDataset ev({{"start", kNum}, {"end", kNum}, {"kind", kStr}, {"value", kNum}});
  for (const Event& e : in.events)
    if (is_fatigue_kind(e.kind)) ev.add_row({n(e.start_s, 3), n(e.end_s, 3), e.kind, n(e.value, 4)});
  const std::string w = cell(o.perclos_window_s, 0) + " s";
  if (tr.any || states.rows() > 0) {
    std::string note = "<p class=\"note\">";
    if (states.rows() > 0)
      note += "Top: the driver state of each frame (poses.csv <code>state</code>; docs/analytics.md "
              "\"Driver state\"). ";
    if (tr.any)
      note += "The lid closure of each frame (0 open … 1 shut; gaps where it is unknown) and "
              "PERCLOS, the share of the trailing " + w + " with the lids at least 80 % closed, "
              "judged once the session spans " + w + " (dashed before: since the start); the "
              "dashed red line is the " + pct(o.perclos_high) + " of <code>perclos_high</code>" +
              (ev.rows() > 0 ? "; shaded, and in lanes below: the fatigue events." : ".");
    s.html(note + "</p>");
    if (states.rows() > 0) p->datasets["driver_state"] = std::move(states);
    const bool with_events = tr.any && ev.rows() > 0;
    if (with_events) p->datasets["fatigue_events"] = std::move(ev);
    p->charts["fatigue"] = charts::fatigue(p->datasets.count("driver_state") > 0, tr.any,
                                           with_events, o.perclos_window_s, o.perclos_high);
    s.chart("fatigue");
  } else {
    s.html("<p class=\"note\">No chart: this poses.csv has no <code>closure</code> and "
           "<code>state</code> columns (written before gazeflow measured fatigue), or the eyes were "
           "never measured.</p>");
  }
  if (!f) {
    s.html("<p class=\"note\">No fatigue statistics in summary.json.</p>");
    p->sections.push_back(std::move(s));
    return;
  }
  const json::Value* counts = at(st, "event_counts");
  const json::Value* b = f->find("blink_parameters");
  std::string tables = "<div class=\"tables\">";
  tables += table({"PERCLOS (P80)", "P70", "mean closure", "highest " + w + " PERCLOS",
                   "longest closure (s)", "microsleeps", "sleeps", "nods", "unresponsive",
                   "PERCLOS high"},
                  {{pct(number(f->find("perclos"))), pct(number(f->find("perclos_p70"))),
                    cell(number(f->find("closure_mean")), 2),
                    pct(number(f->find("perclos_window_max"))),
                    cell(number(f->find("closed_max_s")), 2), shown(f->find("microsleeps")),
                    shown(f->find("sleeps")), shown(f->find("nods")), shown(f->find("unresponsive")),
                    shown(at(counts, event_kind::kPerclosHigh))}},
                  {0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
  if (b)
    tables += table({"blinks", "per min", "mean duration (s)", "p90 duration (s)", "closing (s)",
                     "reopening (s)", "AVR (s)", "long blinks"},
                    {{shown(b->find("count")), cell(number(b->find("rate_per_min")), 1),
                      cell(number(b->find("duration_mean_s")), 3),
                      cell(number(b->find("duration_p90_s")), 3),
                      cell(number(b->find("closing_mean_s")), 3),
                      cell(number(b->find("reopening_mean_s")), 3),
                      cell(number(b->find("avr_mean_s")), 3), pct(number(b->find("long_share")))}},
                    {0, 1, 2, 3, 4, 5, 6, 7});
  tables += "</div>";
  std::vector<std::vector<std::string>> minutes, tasks, episodes;
  if (const json::Value* m = f->find("minutes"))
    for (const json::Value& r : m->array)
      minutes.push_back({shown(r.find("minute")), shown(r.find("blinks")),
                         cell(number(r.find("blink_rate_per_min")), 1),
                         cell(number(r.find("blink_duration_mean_s")), 3),
                         pct(number(r.find("long_blink_share"))), pct(number(r.find("perclos")))});
  if (const json::Value* ts = at(st, "tasks"))
    for (const json::Value& t : ts->array)
      if (const json::Value* tf = t.find("fatigue"))
        tasks.push_back({text(t.find("label")), pct(number(tf->find("perclos"))),
                         shown(at(tf->find("blink_parameters"), "count")),
                         shown(tf->find("microsleeps")), shown(tf->find("sleeps")),
                         shown(tf->find("nods")), shown(tf->find("unresponsive"))});
  if (const json::Value* e = f->find("episodes"))
    for (const json::Value& r : e->array)
      episodes.push_back({text(r.find("kind")), cell(number(r.find("start_s")), 2),
                          cell(number(r.find("end_s")), 2),
                          cell(number(r.find("end_s")) - number(r.find("start_s")), 2),
                          cell(number(r.find("head_drop_deg")), 1)});
  if (!minutes.empty() || !tasks.empty() || !episodes.empty()) {
    tables += "<div class=\"tables\">";
    if (!minutes.empty())
      tables += table({"minute", "blinks", "per min", "mean duration (s)", "long blinks", "PERCLOS"},
                      minutes, {0, 1, 2, 3, 4, 5});
    if (!tasks.empty())
      tables += table({"task", "PERCLOS", "blinks", "microsleeps", "sleeps", "nods", "unresponsive"},
                      tasks, {1, 2, 3, 4, 5, 6});
    if (!episodes.empty())
      tables += "<div class=\"scroll\">" +
                table({"episode", "from (s)", "to (s)", "duration (s)", "head drop (deg)"}, episodes,
                      {1, 2, 3, 4}) +
                "</div>";
    tables += "</div>";
  }
  s.html(tables + "<p class=\"note\">From summary.json <code>statistics.fatigue</code> "
                  "(docs/analytics.md \"Fatigue statistics\"); the highest " + w +
         " PERCLOS is judged only once the session spans " + w + ".</p>");
  p->sections.push_back(std::move(s));
}

void eval_section(const SessionInputs& in, Page* p) {
  Section s{"evaluation", "Evaluation against the ground truth", {}};
  if (!in.have_eval) {
    s.html("<p class=\"note\">" + escape(in.eval_note) + "</p>");
    p->sections.push_back(std::move(s));
    return;
  }
  const EvalReport& r = in.eval;
  s.html("<p class=\"note\">Scored against " + escape(in.session_dir) +
         "/truth.csv as <code>gazeflow eval</code> does (docs/evaluation.md).</p>");
  // Thesis Table 7.1: mean |error| per bin of |true angle|, ours beside the thesis (with BA).
  std::vector<std::vector<std::string>> t71;
  for (const auto* bins : {&r.yaw, &r.pitch, &r.roll}) {
    const char* angle = bins == &r.yaw ? "yaw" : bins == &r.pitch ? "pitch" : "roll";
    for (const BinError& b : *bins)
      t71.push_back({angle, b.bin, std::to_string(b.frames), cell(b.mean_abs_err, 2), cell(b.thesis, 2)});
  }
  std::vector<std::vector<std::string>> m = {
      {"success after model creation", pct(r.success_rate)},
      {"head rotation error, mean / median / p95 (deg)",
       cell(r.geodesic_deg.mean, 2) + " / " + cell(r.geodesic_deg.median, 2) + " / " +
           cell(r.geodesic_deg.p95, 2)},
      {"translation error, mean (mm, head offset removed)", cell(r.translation.residual_mm.mean, 2)},
      {"lost frames", pct(r.loss.lost_fraction) + " (" + std::to_string(r.loss.events) + " losses, " +
                          std::to_string(r.loss.recovered) + " recovered)"},
  };
  if (r.zones.available)
    m.push_back({"zone accuracy (eyes open)", pct(r.zones.accuracy) + " of " +
                                                  std::to_string(r.zones.frames) + " frames"});
  if (r.gaze.available)
    m.push_back({"gaze direction error, mean / median / p90 (deg)",
                 cell(r.gaze.error_deg.mean, 2) + " / " + cell(r.gaze.error_deg.median, 2) + " / " +
                     cell(r.gaze.error_deg.p90, 2)});
  if (r.blinks.available)
    m.push_back({"blinks, precision / recall",
                 cell(r.blinks.precision, 2) + " / " + cell(r.blinks.recall, 2)});
  if (r.distraction.available)
    m.push_back({"PRC, truth / estimate", pct(r.distraction.prc_truth) + " / " +
                                              pct(r.distraction.prc_estimate)});
  s.html("<div class=\"tables\">" + table({"score", "value"}, m) +
         table({"angle", "|true angle| (deg)", "frames", "mean |error| (deg)", "thesis (deg)"}, t71,
               {2, 3, 4}) +
         "</div>");
  CsvDataset ev({{"t", kNum}, {"true_yaw", kNum}, {"est_yaw", kNum}, {"true_pitch", kNum},
                 {"est_pitch", kNum}, {"true_roll", kNum}, {"est_roll", kNum}, {"err", kNum},
                 {"gaze_err", kNum}});
  for (const EvalFrame& f : in.eval_frames)
    ev.add_row({n(f.time_s, 3), n(f.true_yaw_deg, 2), n(f.est_yaw_deg, 2), n(f.true_pitch_deg, 2),
                n(f.est_pitch_deg, 2), n(f.true_roll_deg, 2), n(f.est_roll_deg, 2), n(f.err_deg, 3),
                n(f.gaze_err_deg, 3)});
  p->datasets["eval"] = std::move(ev);
  p->charts["eval_rotation"] = charts::eval_rotation();
  p->charts["eval_errors"] = charts::eval_errors();
  p->charts["eval_histogram"] = charts::eval_error_histogram();
  s.chart("eval_rotation").chart("eval_errors").chart("eval_histogram");
  p->sections.push_back(std::move(s));
}

void settings_section(const SessionInputs& in, Page* p) {
  const json::Value& sum = in.summary;
  std::vector<std::vector<std::string>> run;
  for (const char* k : {"backend", "device", "pose_solver", "seed", "in_flight", "reregister",
                        "wall_s", "fps", "model_features", "extensions", "ba_runs", "ba_keyframes",
                        "ba_solve_ms", "ba_last_rms_px", "missing_frames"})
    if (const json::Value* v = sum.find(k)) run.push_back({k, shown(v)});
  std::vector<std::vector<std::string>> opts;
  if (const json::Value* o = sum.find("options"))
    for (const auto& [k, v] : o->object) opts.push_back({k, shown(&v)});
  std::vector<std::vector<std::string>> input;
  input.push_back({"session", shown(sum.find("session"))});
  input.push_back({"output", in.out_dir});
  if (const json::Value* i = sum.find("input"))
    for (const auto& [k, v] : i->object) input.push_back({k, shown(&v)});
  Section s{"settings", "Settings and speed", {}};
  s.html("<div class=\"tables\">" + table({"run", "value"}, run, {1}) +
         table({"option", "value"}, opts) + table({"input", "value"}, input) + "</div>");
  p->sections.push_back(std::move(s));
}

}  // namespace

Page session_page(const SessionInputs& in) {
  Page p;
  const std::string session = text(in.summary.find("session"));
  p.title = "gazeflow report: " + (session.empty() ? in.out_dir : session);
  const json::Value* st = in.summary.find("statistics");
  p.subtitle = shown(in.summary.find("frames")) + " frames, " +
               cell(number(at(st, "duration_s")), 1) + " s; output " + in.out_dir;
  if (const json::Value* v = in.summary.find("interrupted"))
    p.subtitle += "; the run was interrupted (" + text(v) + ") and covers part of the session";
  if (const json::Value* v = in.summary.find("error"))
    p.subtitle += "; the run stopped on an error: " + text(v);
  const AnalyticsOptions analytics;  // the options gazeflow run uses (docs/formats.md)
  const ClosureTrace closure = closure_trace(in, analytics);
  head_section(in, closure, &p);
  zone_section(in, &p);
  task_section(in, &p);
  events_section(in, &p);
  fatigue_section(in, closure, analytics, &p);
  eval_section(in, &p);
  settings_section(in, &p);
  return p;
}

}  // namespace gazeflow::report
