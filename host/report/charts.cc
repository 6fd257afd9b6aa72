// Vega-Lite specs of the report (https://vega.github.io/vega-lite/docs/).
#include "host/report/charts.h"

#include "host/report/csv_dataset.h"

namespace gazeflow::report::charts {
namespace {

// Lines break at missing values instead of joining across a loss of tracking.
constexpr const char* kBreakAtGaps = "break-paths-show-domains";

Spec parse(const char* text) { return Spec::parse(text); }

// One bar per category (in data order) of a single value, with a tooltip of both; `percent`
// fixes the axis to 0..100.
Spec value_bars(const char* data, const char* category, const char* value, const char* title,
                const char* colour, bool percent) {
  Spec s = parse(R"json({
    "$schema": "https://vega.github.io/schema/vega-lite/v5.json",
    "width": "container", "height": {"step": 20}, "mark": {"type": "bar"},
    "encoding": {"y": {"type": "nominal", "sort": null, "title": null},
                 "x": {"type": "quantitative"}}})json");
  s["data"] = {{"name", data}};
  s["mark"]["color"] = colour;
  s["encoding"]["y"]["field"] = category;
  s["encoding"]["x"]["field"] = value;
  s["encoding"]["x"]["title"] = title;
  if (percent) s["encoding"]["x"]["scale"] = {{"domain", {0, 100}}};
  s["encoding"]["tooltip"] = {{{"field", category}}, {{"field", value}, {"title", title}}};
  return s;
}

}  // namespace

Spec head_rotation() {
  Spec s = parse(R"json({
    "$schema": "https://vega.github.io/schema/vega-lite/v5.json",
    "data": {"name": "frames"}, "width": "container", "height": 260,
    "transform": [{"fold": ["yaw", "pitch", "roll"], "as": ["angle", "deg"]}],
    "mark": {"type": "line", "strokeWidth": 1.2},
    "encoding": {
      "x": {"field": "t", "type": "quantitative", "title": "time (s)"},
      "y": {"field": "deg", "type": "quantitative", "title": "head rotation (deg)"},
      "color": {"field": "angle", "type": "nominal", "sort": ["yaw", "pitch", "roll"],
                "title": null}}})json");
  s["mark"]["invalid"] = kBreakAtGaps;
  return s;
}

Spec tracking() {
  Spec s = parse(R"json({
    "$schema": "https://vega.github.io/schema/vega-lite/v5.json",
    "vconcat": [
      {"data": {"name": "tracking"}, "width": 880, "height": 34,
       "mark": "rect",
       "encoding": {
         "x": {"field": "start", "type": "quantitative", "title": null},
         "x2": {"field": "end"},
         "color": {"field": "state", "type": "nominal", "title": "tracking",
                   "scale": {"domain": ["no model yet", "tracked", "no pose"],
                             "range": ["#b0b7bf", "#2a9d8f", "#e63946"]}},
         "tooltip": [{"field": "state"}, {"field": "start", "title": "from (s)"},
                     {"field": "end", "title": "to (s)"}]}},
      {"data": {"name": "frames"}, "width": 880, "height": 140,
       "mark": {"type": "line", "strokeWidth": 1, "color": "#457b9d"},
       "encoding": {
         "x": {"field": "t", "type": "quantitative", "title": "time (s)"},
         "y": {"field": "inliers", "type": "quantitative", "title": "RANSAC inliers"}}}],
    "resolve": {"scale": {"x": "shared"}}})json");
  s["vconcat"][1]["mark"]["invalid"] = kBreakAtGaps;
  return s;
}

Spec zone_timeline(bool with_truth) {
  Spec s = parse(R"json({
    "$schema": "https://vega.github.io/schema/vega-lite/v5.json",
    "data": {"name": "zone_runs"},
    "mark": "rect",
    "encoding": {
      "x": {"field": "start", "type": "quantitative", "title": "time (s)"},
      "x2": {"field": "end"},
      "y": {"field": "zone", "type": "nominal", "title": null},
      "color": {"field": "zone", "type": "nominal", "legend": null},
      "tooltip": [{"field": "zone"}, {"field": "source"},
                  {"field": "start", "title": "from (s)"}, {"field": "end", "title": "to (s)"}]}})json");
  if (with_truth) {
    s["width"] = 900;
    s["height"] = {{"step", 16}};
    s["encoding"]["row"] = {{"field", "source"}, {"type", "nominal"}, {"title", nullptr},
                            {"sort", {"estimate", "truth"}}};
  } else {
    s["width"] = "container";
    s["height"] = {{"step", 18}};
  }
  return s;
}

Spec dwell_per_task() {
  return parse(R"json({
    "$schema": "https://vega.github.io/schema/vega-lite/v5.json",
    "data": {"name": "dwell"}, "width": "container", "height": {"step": 26},
    "mark": "bar",
    "encoding": {
      "y": {"field": "task", "type": "nominal", "sort": null, "title": null},
      "x": {"field": "dwell_s", "type": "quantitative", "title": "dwell time (s)",
            "stack": "zero"},
      "color": {"field": "zone", "type": "nominal", "title": "zone"},
      "tooltip": [{"field": "task"}, {"field": "zone"}, {"field": "dwell_s", "title": "dwell (s)"}]}})json");
}


Spec prc_per_task() {
  Spec s = value_bars("prc", "task", "prc", "PRC (% of valid frames on the road centre)",
                      "#2a9d8f", true);
  s["height"] = {{"step", 26}};
  return s;
}

Spec events_timeline() {
  return parse(R"json({
    "$schema": "https://vega.github.io/schema/vega-lite/v5.json",
    "data": {"name": "events"}, "width": "container", "height": {"step": 22},
    "encoding": {
      "y": {"field": "kind", "type": "nominal", "title": null},
      "color": {"field": "kind", "type": "nominal", "legend": null},
      "tooltip": [{"field": "kind"}, {"field": "zone"}, {"field": "start", "title": "from (s)"},
                  {"field": "end", "title": "to (s)"}, {"field": "value"}]},
    "layer": [
      {"mark": "rect",
       "encoding": {"x": {"field": "start", "type": "quantitative", "title": "time (s)"},
                    "x2": {"field": "end"}}},
      {"mark": {"type": "tick", "thickness": 1.5},
       "encoding": {"x": {"field": "start", "type": "quantitative"}}}]})json");
}

// The driver states (docs/analytics.md "Driver state") in the colours of the instructor page
// (host/live/web/style.css): alert green, distracted amber, drowsy orange, asleep and
// unresponsive red, unknown grey.
Spec fatigue(bool with_state, bool with_closure, bool with_events, double window_s,
             double perclos_high) {
  Spec s = parse(R"json({
    "$schema": "https://vega.github.io/schema/vega-lite/v5.json",
    "vconcat": [],
    "resolve": {"scale": {"x": "shared", "color": "independent"}}})json");
  if (with_state)
    s["vconcat"].push_back(parse(R"json({
      "data": {"name": "driver_state"}, "width": 880, "height": 34,
      "mark": "rect",
      "encoding": {
        "x": {"field": "start", "type": "quantitative", "title": null},
        "x2": {"field": "end"},
        "color": {"field": "state", "type": "nominal", "title": "driver state",
                  "scale": {"domain": ["alert", "distracted", "drowsy", "asleep", "unresponsive", "unknown"],
                            "range": ["#2a9d8f", "#e9a400", "#f3722c", "#d62828", "#8b0000", "#b0b7bf"]}},
        "tooltip": [{"field": "state"}, {"field": "start", "title": "from (s)"},
                    {"field": "end", "title": "to (s)"}]}})json"));
  if (!with_closure) return s;
  const std::string w = CsvDataset::num(window_s, 1) + " s";
  const std::string trailing = "PERCLOS, trailing " + w, early = "PERCLOS since the start (< " + w + ")";
  Spec lines = parse(R"json({
    "data": {"name": "frames"},
    "transform": [{"fold": ["closure", "perclos", "perclos_start"], "as": ["key", "v"]}],
    "mark": {"type": "line"},
    "encoding": {
      "x": {"field": "t", "type": "quantitative", "title": "time (s)"},
      "y": {"field": "v", "type": "quantitative", "scale": {"domain": [0, 1]},
            "title": "closure, PERCLOS (0 open … 1 shut)"},
      "color": {"field": "series", "type": "nominal", "title": null},
      "strokeDash": {"field": "series", "type": "nominal", "legend": null},
      "size": {"field": "series", "type": "nominal", "legend": null}}})json");
  lines["mark"]["invalid"] = kBreakAtGaps;
  if (with_events) lines["encoding"]["x"]["title"] = nullptr;  // the lanes below carry it
  lines["transform"].push_back({{"calculate", "datum.key == 'closure' ? 'closure (per frame)' : datum.key == 'perclos' ? '" +
                                                  trailing + "' : '" + early + "'"},
                                {"as", "series"}});
  const Spec domain = {"closure (per frame)", trailing, early};
  lines["encoding"]["color"]["scale"] = {{"domain", domain}, {"range", {"#8d99ae", "#1d3557", "#1d3557"}}};
  lines["encoding"]["strokeDash"]["scale"] = {{"domain", domain},
                                              {"range", {Spec::array({1, 0}), Spec::array({1, 0}), Spec::array({5, 3})}}};
  lines["encoding"]["size"]["scale"] = {{"domain", domain}, {"range", {1, 2.4, 2.4}}};
  Spec rule = parse(R"json({
    "data": {"values": [{}]},
    "mark": {"type": "rule", "color": "#e63946", "strokeDash": [3, 3]},
    "encoding": {"y": {"datum": 0}}})json");
  rule["encoding"]["y"]["datum"] = perclos_high;
  Spec closure = {{"width", 880}, {"height", 200}, {"layer", Spec::array()},
                  {"resolve", {{"scale", {{"color", "independent"}}}}}};
  // The fatigue events: shaded under the closure, and each kind in a lane of its own below.
  const Spec kinds = {"microsleep", "sleep", "nod", "unresponsive", "perclos_high"};
  const Spec kind_colours = {"#f3722c", "#d62828", "#7b2cbf", "#3d0c02", "#e9a400"};
  if (with_events)
    closure["layer"].push_back(parse(R"json({
      "data": {"name": "fatigue_events"},
      "mark": {"type": "rect", "opacity": 0.2},
      "encoding": {
        "x": {"field": "start", "type": "quantitative"},
        "x2": {"field": "end"},
        "color": {"field": "kind", "type": "nominal", "title": "fatigue event"},
        "tooltip": [{"field": "kind"}, {"field": "start", "title": "from (s)"},
                    {"field": "end", "title": "to (s)"}, {"field": "value"}]}})json"));
  if (with_events)
    closure["layer"][0]["encoding"]["color"]["scale"] = {{"domain", kinds}, {"range", kind_colours}};
  closure["layer"].push_back(std::move(lines));
  closure["layer"].push_back(std::move(rule));
  s["vconcat"].push_back(std::move(closure));
  if (with_events) {
    Spec lanes = parse(R"json({
      "data": {"name": "fatigue_events"}, "width": 880, "height": {"step": 16},
      "mark": "rect",
      "encoding": {
        "x": {"field": "start", "type": "quantitative", "title": "time (s)"},
        "x2": {"field": "end"},
        "y": {"field": "kind", "type": "nominal", "title": null},
        "color": {"field": "kind", "type": "nominal", "legend": null},
        "tooltip": [{"field": "kind"}, {"field": "start", "title": "from (s)"},
                    {"field": "end", "title": "to (s)"}, {"field": "value"}]}})json");
    lanes["encoding"]["y"]["sort"] = kinds;
    lanes["encoding"]["color"]["scale"] = {{"domain", kinds}, {"range", kind_colours}};
    s["vconcat"].push_back(std::move(lanes));
  }
  return s;
}

Spec eval_rotation() {
  Spec s = parse(R"json({
    "$schema": "https://vega.github.io/schema/vega-lite/v5.json",
    "data": {"name": "eval"}, "width": 900, "height": 130,
    "transform": [
      {"fold": ["true_yaw", "est_yaw", "true_pitch", "est_pitch", "true_roll", "est_roll"],
       "as": ["key", "deg"]},
      {"calculate": "split(datum.key, '_')[0] == 'true' ? 'truth' : 'estimate'", "as": "source"},
      {"calculate": "split(datum.key, '_')[1]", "as": "angle"}],
    "mark": {"type": "line", "strokeWidth": 1.1},
    "encoding": {
      "x": {"field": "t", "type": "quantitative", "title": "time (s)"},
      "y": {"field": "deg", "type": "quantitative", "title": "deg"},
      "color": {"field": "source", "type": "nominal", "title": null,
                "scale": {"domain": ["truth", "estimate"], "range": ["#8d99ae", "#e76f51"]}},
      "row": {"field": "angle", "type": "nominal", "sort": ["yaw", "pitch", "roll"], "title": null}}})json");
  s["mark"]["invalid"] = kBreakAtGaps;
  return s;
}

Spec eval_errors() {
  Spec s = parse(R"json({
    "$schema": "https://vega.github.io/schema/vega-lite/v5.json",
    "data": {"name": "eval"}, "width": "container", "height": 200,
    "transform": [{"fold": ["err", "gaze_err"], "as": ["key", "deg"]},
                  {"calculate": "datum.key == 'err' ? 'head rotation (geodesic)' : 'gaze direction'",
                   "as": "error"}],
    "mark": {"type": "line", "strokeWidth": 1},
    "encoding": {
      "x": {"field": "t", "type": "quantitative", "title": "time (s)"},
      "y": {"field": "deg", "type": "quantitative", "title": "error (deg)"},
      "color": {"field": "error", "type": "nominal", "title": null}}})json");
  s["mark"]["invalid"] = kBreakAtGaps;
  return s;
}

Spec eval_error_histogram() {
  return parse(R"json({
    "$schema": "https://vega.github.io/schema/vega-lite/v5.json",
    "data": {"name": "eval"}, "width": "container", "height": 180,
    "transform": [{"filter": "isValid(datum.err)"}],
    "mark": {"type": "bar", "color": "#457b9d"},
    "encoding": {
      "x": {"field": "err", "type": "quantitative", "bin": {"maxbins": 40},
            "title": "head rotation error (deg, geodesic)"},
      "y": {"aggregate": "count", "type": "quantitative", "title": "frames"}}})json");
}



Spec batch_prc() { return value_bars("sessions", "name", "prc", "PRC (%)", "#2a9d8f", true); }

Spec batch_perclos() {
  return value_bars("sessions", "name", "perclos", "PERCLOS (% of time with the lids ≥ 80 % closed)",
                    "#f3722c", true);
}

Spec batch_speed() {
  return value_bars("sessions", "name", "fps", "tracked frames per second", "#457b9d", false);
}

Spec batch_events() {
  return parse(R"json({
    "$schema": "https://vega.github.io/schema/vega-lite/v5.json",
    "data": {"name": "batch_events"}, "width": "container", "height": {"step": 20},
    "mark": "bar",
    "encoding": {
      "y": {"field": "name", "type": "nominal", "sort": null, "title": null},
      "x": {"field": "count", "type": "quantitative", "title": "events", "stack": "zero"},
      "color": {"field": "kind", "type": "nominal", "title": "event"},
      "tooltip": [{"field": "name"}, {"field": "kind"}, {"field": "count"}]}})json");
}

}  // namespace gazeflow::report::charts
