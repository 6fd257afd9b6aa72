// The Vega-Lite specs of the report's charts. Each draws a named dataset (CsvDataset) whose
// columns are listed here; all plotting is Vega-Lite's, this only says what goes where.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

namespace gazeflow::report::charts {

using Spec = nlohmann::ordered_json;

// "frames": t, yaw, pitch, roll (empty without a pose).
Spec head_rotation();
// "tracking": start, end, state (no model yet | tracked | no pose); "frames": t, inliers.
Spec tracking();
// Fig. 7.19, the gaze zone over time. "zone_runs": start, end, zone, source (estimate | truth);
// with_truth draws a row per source.
Spec zone_timeline(bool with_truth);
// Fig. 7.22, dwell per zone for the session and each task. "dwell": task, zone, dwell_s.
Spec dwell_per_task();
// PRC per task. "prc": task, prc (percent).
Spec prc_per_task();
// "events": start, end, kind, zone, value.
Spec events_timeline();
// Fatigue over time, on one time axis: a strip of the driver state ("driver_state": start,
// end, state) when with_state; the lid closure per frame and the trailing PERCLOS ("frames":
// t, closure, perclos, perclos_start) with the PERCLOS-high threshold when with_closure,
// under the fatigue events as shaded intervals ("fatigue_events": start, end, kind, value)
// when with_events. window_s labels the PERCLOS window.
Spec fatigue(bool with_state, bool with_closure, bool with_events, double window_s,
             double perclos_high);
// "eval": t, true_yaw, est_yaw, true_pitch, est_pitch, true_roll, est_roll, err, gaze_err.
Spec eval_rotation();
Spec eval_errors();
Spec eval_error_histogram();
// Batch overview. "sessions": name, prc, fps, perclos (percent); "batch_events": name, kind,
// count.
Spec batch_prc();
Spec batch_perclos();
Spec batch_speed();
Spec batch_events();

}  // namespace gazeflow::report::charts
