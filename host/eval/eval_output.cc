// eval.json writer and stdout table.
#include "host/eval/eval_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "host/io/json.h"

namespace gazeflow {
namespace {

void write_stats(json::JsonWriter& w, const char* key, const ErrorStats& s) {
  w.key(key).begin_object();
  w.key("frames").value(s.count);
  w.key("mean").value(s.mean);
  w.key("median").value(s.median);
  w.key("p95").value(s.p95);
  w.key("max").value(s.max);
  w.end_object();
}

void write_bins(json::JsonWriter& w, const char* key, const std::vector<BinError>& bins) {
  w.key(key).begin_array();
  for (const auto& b : bins) {
    w.begin_object();
    w.key("bin").value(b.bin);
    w.key("frames").value(b.frames);
    w.key("mean_abs_err").value(b.mean_abs_err);
    w.key("thesis").value(b.thesis);
    w.end_object();
  }
  w.end_array();
}

// Gaze errors report mean / median / p90 (the tail of a gaze estimate is wide), and p95 next
// to it so the tail compares with the pose errors' p95.
void write_gaze_stats(json::JsonWriter& w, const ErrorStats& s) {
  w.begin_object();
  w.key("frames").value(s.count);
  w.key("mean_deg").value(s.mean);
  w.key("median_deg").value(s.median);
  w.key("p90_deg").value(s.p90);
  w.key("p95_deg").value(s.p95);
  w.end_object();
}

// Per-zone recall and precision, then the worst recall (null when no zone has enough frames).
void write_zone_recall(json::JsonWriter& w, const ZoneEval& z) {
  w.key("per_zone").begin_object();
  for (const auto& [zone, s] : z.per_zone) {
    w.key(zone).begin_object();
    w.key("frames").value(s.frames);
    w.key("recall").value(s.recall);
    w.key("precision").value(s.precision);
    w.end_object();
  }
  w.end_object();
  w.key("min_recall").value(z.min_recall);
  if (z.min_recall_zone.empty()) w.key("min_recall_zone").null();
  else w.key("min_recall_zone").value(z.min_recall_zone);
}

void write_truth_estimate(json::JsonWriter& w, const char* key, double truth, double est,
                          double diff) {
  w.key(key).begin_object();
  w.key("truth").value(truth);
  w.key("estimate").value(est);
  w.key("diff").value(diff);
  w.end_object();
}

void write_gaze(json::JsonWriter& w, const GazeEval& g) {
  w.key("gaze");
  if (!g.available) {
    w.null();
    return;
  }
  w.begin_object();
  w.key("frames").value(g.error_deg.count);
  w.key("mean_deg").value(g.error_deg.mean);
  w.key("median_deg").value(g.error_deg.median);
  w.key("p90_deg").value(g.error_deg.p90);
  w.key("p95_deg").value(g.error_deg.p95);
  w.key("by_source").begin_object();
  for (const auto& [source, stats] : g.by_source) write_gaze_stats(w.key(source), stats);
  w.end_object();
  w.key("by_vertical").begin_object();
  for (const auto& [dir, stats] : g.by_vertical) write_gaze_stats(w.key(dir), stats);
  w.end_object();
  w.end_object();
}

void write_distraction(json::JsonWriter& w, const DistractionEval& d) {
  w.key("distraction");
  if (!d.available) {
    w.null();
    return;
  }
  w.begin_object();
  w.key("frames").value(d.frames);
  write_truth_estimate(w, "prc", d.prc_truth, d.prc_estimate, d.prc_diff);
  write_truth_estimate(w, "eyes_off_road_s", d.eyes_off_road_s_truth,
                       d.eyes_off_road_s_estimate, d.eyes_off_road_s_diff);
  w.key("blinks").begin_object();
  w.key("truth").value(d.blinks_truth);
  w.key("estimate").value(d.blinks_estimate);
  w.end_object();
  w.key("events").begin_object();
  for (const EventMatch& m : d.events) {
    w.key(m.kind).begin_object();
    w.key("truth").value(m.truth);
    w.key("found").value(m.found);
    w.key("estimated").value(m.estimated);
    w.key("invented").value(m.invented);
    w.end_object();
  }
  w.end_object();
  w.end_object();
}

void write_fatigue(json::JsonWriter& w, const FatigueEval& f) {
  w.key("fatigue");
  if (!f.available) {
    w.null();
    return;
  }
  w.begin_object();
  const ClosureEval& c = f.closure;
  w.key("closure").begin_object();
  w.key("frames_after_init").value(c.frames_after_init);
  w.key("frames").value(c.frames);
  w.key("coverage").value(c.coverage);
  w.key("mean_abs_err").value(c.mean_abs_err);
  w.key("right").begin_object();
  w.key("frames").value(c.frames_right);
  w.key("mean_abs_err").value(c.mean_abs_err_right);
  w.end_object();
  w.key("left").begin_object();
  w.key("frames").value(c.frames_left);
  w.key("mean_abs_err").value(c.mean_abs_err_left);
  w.end_object();
  w.end_object();
  const PerclosEval& p = f.perclos;
  w.key("perclos").begin_object();
  w.key("window_s").value(p.window_s);
  w.key("windows_scored").value(p.scored);
  w.key("max_abs_err_points").value(p.max_abs_err_points);
  w.key("mean_abs_err_points").value(p.mean_abs_err_points);
  w.key("session").begin_object();
  w.key("truth").value(p.session_truth);
  w.key("estimate").value(p.session_estimate);
  w.key("diff_points").value(p.session_diff_points);
  w.end_object();
  w.key("windows").begin_array();
  for (const PerclosWindowScore& s : p.windows) {
    w.begin_object();
    w.key("start_s").value(s.start_s);
    w.key("end_s").value(s.end_s);
    w.key("truth").value(s.truth);
    w.key("estimate").value(s.estimate);
    w.key("abs_err_points").value(s.abs_err_points);
    w.end_object();
  }
  w.end_array();
  w.end_object();
  w.key("events").begin_object();
  for (const FatigueEventMatch& m : f.events) {
    w.key(m.kind).begin_object();
    w.key("truth").value(m.truth);
    w.key("found").value(m.found);
    w.key("estimated").value(m.estimated);
    w.key("recall").value(m.recall);
    w.key("precision").value(m.precision);
    w.end_object();
  }
  w.end_object();
  w.key("false_alarms").begin_object();
  w.key("count").value(f.false_alarms);
  w.key("hours").value(f.hours);
  w.key("per_hour").value(f.false_alarms_per_hour);
  w.end_object();
  w.end_object();
}

std::string fmt(double v, const char* spec = "%.2f") {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, spec, v);
  return buf;
}

// snprintf for string fields only; `f` has at most five %s conversions.
void append(std::string* out, const char* f, const std::string& a, const std::string& b = "",
            const std::string& c = "", const std::string& d = "", const std::string& e = "") {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, a.c_str(), b.c_str(), c.c_str(), d.c_str(), e.c_str());
  *out += buf;
}

// One split of the gaze error: "  eyes  mean 1.20  median ...  (N frames)", the name padded to
// `width` so that the lines of one split align.
void format_gaze_line(std::string* o, const std::string& name, size_t width, const ErrorStats& s) {
  const std::string padded = name + std::string(width > name.size() ? width - name.size() : 0, ' ');
  append(o, "  %s mean %s  median %s  p90 %s", padded, fmt(s.mean), fmt(s.median), fmt(s.p90));
  append(o, "  p95 %s  (%s frames)\n", fmt(s.p95), std::to_string(s.count));
}

// After the confusion matrix, zone names padded to `width` like its rows.
void format_zone_recall(std::string* o, const ZoneEval& z, size_t width) {
  for (const auto& [zone, s] : z.per_zone)
    append(o, "  recall  %s %6s of %-5s precision %6s\n",
           zone + std::string(width - zone.size(), ' '), fmt(100 * s.recall, "%.1f%%"),
           std::to_string(s.frames), fmt(100 * s.precision, "%.1f%%"));
  if (!z.min_recall_zone.empty())
    append(o, "  lowest recall: %s %s%% (zones with at least %s eyes-open frames)\n",
           z.min_recall_zone, fmt(100 * z.min_recall, "%.1f"), std::to_string(kMinRecallFrames));
}

}  // namespace

std::string eval_report_json(const EvalReport& r) {
  json::JsonWriter w;
  w.begin_object();
  if (r.init_frame >= 0) w.key("init_frame").value(r.init_frame);
  else w.key("init_frame").null();
  w.key("frames").begin_object();
  w.key("truth").value(r.truth_frames);
  w.key("poses").value(r.pose_frames);
  w.key("matched").value(r.matched_frames);
  w.key("truth_without_pose").value(r.truth_without_pose);
  w.key("poses_without_truth").value(r.poses_without_truth);
  w.key("after_init").value(r.frames_after_init);
  w.key("success").value(r.success_frames);
  w.end_object();
  w.key("success_rate").value(r.success_rate);
  w.key("lost_fraction").value(r.loss.lost_fraction);
  write_stats(w, "geodesic_deg", r.geodesic_deg);
  w.key("table").begin_object();
  write_bins(w, "yaw", r.yaw);
  write_bins(w, "pitch", r.pitch);
  write_bins(w, "roll", r.roll);
  w.end_object();
  w.key("translation_mm").begin_object();
  w.key("frames").value(r.translation.residual_mm.count);
  w.key("mean").value(r.translation.residual_mm.mean);
  w.key("median").value(r.translation.residual_mm.median);
  w.key("p95").value(r.translation.residual_mm.p95);
  w.key("max").value(r.translation.residual_mm.max);
  w.key("head_offset_mm").begin_array();
  for (int i = 0; i < 3; ++i) w.value(r.translation.head_offset_mm[i]);
  w.end_array();
  w.end_object();
  w.key("loss").begin_object();
  w.key("frames").value(r.loss.frames);
  w.key("lost_frames").value(r.loss.lost_frames);
  w.key("lost_fraction").value(r.loss.lost_fraction);
  w.key("events").value(r.loss.events);
  w.key("recovered").value(r.loss.recovered);
  w.key("recover_mean_s").value(r.loss.recover_mean_s);
  w.key("recover_max_s").value(r.loss.recover_max_s);
  w.end_object();
  w.key("return_to_frontal").begin_object();
  w.key("excursion_deg").value(r.frontal_return.excursion_deg);
  w.key("frames").value(r.frontal_return.frames);
  w.key("mean_err_deg").value(r.frontal_return.mean_err_deg);
  w.end_object();
  w.key("zones");
  if (!r.zones.available) {
    w.null();
  } else {
    w.begin_object();
    w.key("frames").value(r.zones.frames);
    w.key("correct").value(r.zones.correct);
    w.key("accuracy").value(r.zones.accuracy);
    w.key("all_frames").value(r.zones.all_frames);
    w.key("all_correct").value(r.zones.all_correct);
    w.key("accuracy_all_frames").value(r.zones.accuracy_all_frames);
    w.key("labels").begin_array();
    for (const auto& l : r.zones.labels) w.value(l);
    w.end_array();
    w.key("confusion").begin_array();  // rows: truth, columns: estimate
    for (const auto& row : r.zones.confusion) {
      w.begin_array();
      for (int c : row) w.value(c);
      w.end_array();
    }
    w.end_array();
    write_zone_recall(w, r.zones);
    w.end_object();
  }
  w.key("blinks");
  if (!r.blinks.available) {
    w.null();
  } else {
    w.begin_object();
    w.key("truth_blinks").value(r.blinks.truth_blinks);
    w.key("estimated_blinks").value(r.blinks.estimated_blinks);
    w.key("truth_detected").value(r.blinks.truth_detected);
    w.key("estimated_matched").value(r.blinks.estimated_matched);
    w.key("precision").value(r.blinks.precision);
    w.key("recall").value(r.blinks.recall);
    w.end_object();
  }
  write_gaze(w, r.gaze);
  w.key("eye_open");
  if (!r.eye_open.available) {
    w.null();
  } else {
    w.begin_object();
    w.key("frames").value(r.eye_open.frames);
    w.key("mean_abs_err").value(r.eye_open.mean_abs_err);
    w.end_object();
  }
  write_distraction(w, r.distraction);
  write_fatigue(w, r.fatigue);
  w.end_object();
  return w.str();
}

std::string format_eval_table(const EvalReport& r) {
  std::string o;
  append(&o, "init frame %s; frames: truth %s, poses %s, matched %s\n",
         r.init_frame >= 0 ? std::to_string(r.init_frame) : "none (no model created)",
         std::to_string(r.truth_frames), std::to_string(r.pose_frames),
         std::to_string(r.matched_frames));
  if (r.truth_without_pose || r.poses_without_truth)
    append(&o, "unmatched: %s truth frames without a pose row, %s pose rows without truth\n",
           std::to_string(r.truth_without_pose), std::to_string(r.poses_without_truth));
  append(&o, "success after init: %s%% of %s frames\n", fmt(100 * r.success_rate, "%.1f"),
         std::to_string(r.frames_after_init));
  o += "\nMean absolute error (deg) by |true relative angle| (thesis Table 7.1, with BA)\n";
  append(&o, "  %-6s %-9s %8s %8s %8s\n", "angle", "bin", "frames", "error", "thesis");
  const std::pair<const char*, const std::vector<BinError>*> rows[] = {
      {"yaw", &r.yaw}, {"pitch", &r.pitch}, {"roll", &r.roll}};
  for (const auto& [name, bins] : rows)
    for (const auto& b : *bins)
      append(&o, "  %-6s %-9s %8s %8s %8s\n", name, b.bin, std::to_string(b.frames),
             fmt(b.mean_abs_err), fmt(b.thesis));
  o += "\n";
  const auto& g = r.geodesic_deg;
  append(&o, "geodesic rotation error (deg): mean %s  median %s  p95 %s  (%s frames)\n",
         fmt(g.mean), fmt(g.median), fmt(g.p95), std::to_string(g.count));
  const auto& t = r.translation;
  append(&o, "translation error (mm, head offset removed): mean %s  median %s  p95 %s\n",
         fmt(t.residual_mm.mean), fmt(t.residual_mm.median), fmt(t.residual_mm.p95));
  append(&o, "  fitted model-centre offset in the head frame (mm): %s %s %s\n",
         fmt(t.head_offset_mm[0], "%.1f"), fmt(t.head_offset_mm[1], "%.1f"),
         fmt(t.head_offset_mm[2], "%.1f"));
  append(&o, "lost frames: %s%% (%s of %s)\n", fmt(100 * r.loss.lost_fraction, "%.1f"),
         std::to_string(r.loss.lost_frames), std::to_string(r.loss.frames));
  append(&o, "  %s loss events, %s recovered, recovery mean %s s max %s s\n",
         std::to_string(r.loss.events), std::to_string(r.loss.recovered),
         fmt(r.loss.recover_mean_s), fmt(r.loss.recover_max_s));
  if (r.frontal_return.frames > 0)
    append(&o, "back to frontal after a %s deg excursion: mean error %s deg (%s frames)\n",
           fmt(r.frontal_return.excursion_deg, "%.0f"), fmt(r.frontal_return.mean_err_deg),
           std::to_string(r.frontal_return.frames));
  if (r.zones.available) {
    append(&o, "zone accuracy: %s%% of %s frames with eyes open and a true zone\n",
           fmt(100 * r.zones.accuracy, "%.1f"), std::to_string(r.zones.frames));
    append(&o, "  all frames with a true zone: %s%% of %s\n",
           fmt(100 * r.zones.accuracy_all_frames, "%.1f"), std::to_string(r.zones.all_frames));
    size_t width = 0;
    for (const auto& l : r.zones.labels) width = std::max(width, l.size());
    o += "  confusion (rows truth, columns estimate):\n  " + std::string(width + 5, ' ');
    for (size_t c = 0; c < r.zones.labels.size(); ++c)
      append(&o, " %6s", std::string("c").append(std::to_string(c)));
    o += "\n";
    for (size_t i = 0; i < r.zones.labels.size(); ++i) {
      const auto& l = r.zones.labels[i];
      append(&o, "  c%-2s %s", std::to_string(i), l + std::string(width - l.size(), ' '));
      for (int n : r.zones.confusion[i]) append(&o, " %6s", std::to_string(n));
      o += "\n";
    }
    format_zone_recall(&o, r.zones, width);
  }
  if (r.blinks.available) {
    append(&o, "blinks: precision %s  recall %s  (%s true, %s detected)\n",
           fmt(r.blinks.precision), fmt(r.blinks.recall), std::to_string(r.blinks.truth_blinks),
           std::to_string(r.blinks.estimated_blinks));
  }
  if (r.eye_open.available)
    append(&o, "eye openness: mean |error| %s (%s frames with an estimate)\n",
           fmt(r.eye_open.mean_abs_err, "%.3f"), std::to_string(r.eye_open.frames));
  if (r.gaze.available) {
    const ErrorStats& g = r.gaze.error_deg;
    append(&o, "gaze direction error (deg): mean %s  median %s  p90 %s  (%s frames, eyes open)\n",
           fmt(g.mean), fmt(g.median), fmt(g.p90), std::to_string(g.count));
    for (const auto& [source, s] : r.gaze.by_source) format_gaze_line(&o, source, 5, s);
    for (const auto& [dir, s] : r.gaze.by_vertical) format_gaze_line(&o, "pitch " + dir, 11, s);
  }
  if (r.distraction.available) {
    const DistractionEval& d = r.distraction;
    append(&o, "distraction, truth / estimate: PRC %s / %s (diff %s)", fmt(d.prc_truth, "%.3f"),
           fmt(d.prc_estimate, "%.3f"), fmt(d.prc_diff, "%+.3f"));
    append(&o, ", eyes off road %s / %s s (diff %s)", fmt(d.eyes_off_road_s_truth, "%.1f"),
           fmt(d.eyes_off_road_s_estimate, "%.1f"), fmt(d.eyes_off_road_s_diff, "%+.1f"));
    append(&o, ", blinks %s / %s\n", std::to_string(d.blinks_truth),
           std::to_string(d.blinks_estimate));
    append(&o, "  %-20s %6s %6s %9s %8s\n", "event", "truth", "found", "estimated", "invented");
    for (const EventMatch& m : d.events)
      append(&o, "  %-20s %6s %6s %9s %8s\n", m.kind, std::to_string(m.truth),
             std::to_string(m.found), std::to_string(m.estimated), std::to_string(m.invented));
  }
  if (r.fatigue.available) {
    const FatigueEval& f = r.fatigue;
    const ClosureEval& c = f.closure;
    append(&o, "lid closure: mean |error| %s (right %s, left %s), estimated on %s%% of %s frames\n",
           fmt(c.mean_abs_err, "%.3f"), fmt(c.mean_abs_err_right, "%.3f"),
           fmt(c.mean_abs_err_left, "%.3f"), fmt(100 * c.coverage, "%.1f"),
           std::to_string(c.frames_after_init));
    const PerclosEval& p = f.perclos;
    append(&o, "PERCLOS (P80) session, truth / estimate: %s%% / %s%% (diff %s points)\n",
           fmt(100 * p.session_truth, "%.1f"), fmt(100 * p.session_estimate, "%.1f"),
           fmt(p.session_diff_points, "%+.1f"));
    append(&o, "  per %s s window: |error| max %s mean %s points (%s of ",
           fmt(p.window_s, "%g"), fmt(p.max_abs_err_points, "%.1f"),
           fmt(p.mean_abs_err_points, "%.1f"), std::to_string(p.scored));
    append(&o, "%s windows judged on both sides)\n", std::to_string(p.windows.size()));
    for (const PerclosWindowScore& s : p.windows)
      append(&o, "    %s-%s s  truth %s%%  estimate %s%%\n", fmt(s.start_s, "%.0f"),
             fmt(s.end_s, "%.0f"), fmt(100 * s.truth, "%.1f"), fmt(100 * s.estimate, "%.1f"));
    append(&o, "  %-20s %6s %6s %9s %s\n", "fatigue event", "truth", "found", "estimated",
           "  recall precision");
    for (const FatigueEventMatch& m : f.events) {
      char rp[64];
      std::snprintf(rp, sizeof rp, "%8s %9s", fmt(m.recall).c_str(), fmt(m.precision).c_str());
      append(&o, "  %-20s %6s %6s %9s %s\n", m.kind, std::to_string(m.truth),
             std::to_string(m.found), std::to_string(m.estimated), rp);
    }
    append(&o, "  false fatigue alarms: %s in %s h (%s per hour)\n", std::to_string(f.false_alarms),
           fmt(f.hours, "%.3f"), fmt(f.false_alarms_per_hour, "%.1f"));
  }
  return o;
}

}  // namespace gazeflow
