// Offline analytics on both sides and event matching by kind.
#include "host/eval/distraction_metrics.h"

#include <string_view>

#include <algorithm>
#include <iterator>

#include "engine/analytics/analyse_offline.h"
#include "host/eval/fatigue_metrics.h"

namespace gazeflow {
namespace {

bool overlap(const Event& a, const Event& b, double tolerance_s) {
  return a.start_s - tolerance_s < b.end_s + tolerance_s &&
         b.start_s - tolerance_s < a.end_s + tolerance_s;
}

std::vector<Event> of_kind(const std::vector<Event>& events, const std::string& kind) {
  std::vector<Event> out;
  std::copy_if(events.begin(), events.end(), std::back_inserter(out),
               [&](const Event& e) { return e.kind == kind; });
  return out;
}

}  // namespace

EventMatch match_events(const std::string& kind, const std::vector<Event>& truth,
                        const std::vector<Event>& estimate, double tolerance_s) {
  const std::vector<Event> t = of_kind(truth, kind), e = of_kind(estimate, kind);
  EventMatch m;
  m.kind = kind;
  m.truth = static_cast<int>(t.size());
  m.estimated = static_cast<int>(e.size());
  for (const Event& te : t)
    m.found += std::any_of(e.begin(), e.end(),
                           [&](const Event& ee) { return overlap(te, ee, tolerance_s); });
  for (const Event& ee : e)
    m.invented += std::none_of(t.begin(), t.end(),
                               [&](const Event& te) { return overlap(te, ee, tolerance_s); });
  return m;
}

Status distraction_scores(const std::vector<GazeSample>& truth,
                          const std::vector<GazeSample>& estimate, const EvalOptions& options,
                          DistractionEval* out) {
  AnalyticsOptions analytics;
  analytics.closed_below = options.blink_eye_open_below;  // the same blinks as BlinkEval
  std::vector<Event> truth_events, est_events;
  SessionStatistics ts, es;
  if (Status s = analyse_offline(truth, analytics, {}, &truth_events, &ts); !s.ok()) return s;
  if (Status s = analyse_offline(estimate, analytics, {}, &est_events, &es); !s.ok()) return s;
  DistractionEval d;
  d.frames = static_cast<int>(truth.size());
  d.prc_truth = ts.prc;
  d.prc_estimate = es.prc;
  d.prc_diff = es.prc - ts.prc;
  d.eyes_off_road_s_truth = ts.eyes_off_road_s;
  d.eyes_off_road_s_estimate = es.eyes_off_road_s;
  d.eyes_off_road_s_diff = es.eyes_off_road_s - ts.eyes_off_road_s;
  d.blinks_truth = ts.blinks;
  d.blinks_estimate = es.blinks;
  // BlinkEval scores blinks, FatigueEval the fatigue kinds.
  for (const char* kind : event_kind::kAll)
    if (std::string_view(kind) != event_kind::kBlink && !is_fatigue_kind(kind))
      d.events.push_back(match_events(kind, truth_events, est_events,
                                      options.event_match_tolerance_s));
  *out = std::move(d);
  return Status::Ok();
}

}  // namespace gazeflow
