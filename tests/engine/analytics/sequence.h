// Hand-written zone sequences for the analytics tests: runs of frames at a fixed rate, and
// a helper that runs the monitor and records at which frame each event and onset came out.
#pragma once
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/analytics/distraction_monitor.h"

namespace gazeflow::testing {

class ZoneSequence {
 public:
  explicit ZoneSequence(double fps) : fps_(fps) {}

  // `frames` valid frames on `zone` ("" = none of the zones), eyes at `eye_open`.
  ZoneSequence& zone(const std::string& zone, int frames, double eye_open = 0.9) {
    for (int i = 0; i < frames; ++i) push(true, zone, eye_open);
    return *this;
  }
  ZoneSequence& none(int frames) { return zone("", frames); }
  ZoneSequence& invalid(int frames) {
    for (int i = 0; i < frames; ++i) push(false, "", NAN);
    return *this;
  }
  const std::vector<GazeSample>& samples() const { return samples_; }
  int size() const { return static_cast<int>(samples_.size()); }
  double fps() const { return fps_; }

 private:
  void push(bool valid, const std::string& zone, double eye_open) {
    GazeSample s;
    s.frame = size();
    s.time_s = s.frame / fps_;
    s.valid = valid;
    s.zone = zone;
    s.eye_open = eye_open;
    samples_.push_back(s);
  }
  double fps_;
  std::vector<GazeSample> samples_;
};

// An event or onset and the frame of the sample whose add() (or finish(): -1) reported it.
struct Reported {
  Event event;
  int at_frame;
};

struct MonitorRun {
  std::vector<Reported> completed, onsets;
  SessionStatistics stats;

  std::vector<Reported> completed_of(const std::string& kind) const { return of(completed, kind); }
  std::vector<Reported> onsets_of(const std::string& kind) const { return of(onsets, kind); }

 private:
  static std::vector<Reported> of(const std::vector<Reported>& v, const std::string& kind) {
    std::vector<Reported> out;
    for (const Reported& r : v)
      if (r.event.kind == kind) out.push_back(r);
    return out;
  }
};

inline MonitorRun run_monitor(const ZoneSequence& seq, const AnalyticsOptions& options = {},
                       const std::vector<TaskInterval>& tasks = {}) {
  MonitorRun run;
  std::unique_ptr<DistractionMonitor> monitor;
  const Status created = DistractionMonitor::Create(options, tasks, &monitor);
  EXPECT_TRUE(created.ok()) << created.message();
  if (!created.ok()) return run;
  for (const GazeSample& s : seq.samples()) {
    std::vector<Event> completed, onsets;
    const Status added = monitor->add(s, &completed, &onsets);
    EXPECT_TRUE(added.ok()) << added.message();
    for (const Event& e : completed) run.completed.push_back({e, s.frame});
    for (const Event& e : onsets) run.onsets.push_back({e, s.frame});
  }
  std::vector<Event> completed;
  monitor->finish(&completed);
  for (const Event& e : completed) run.completed.push_back({e, -1});
  run.stats = monitor->statistics();
  return run;
}

inline const ZoneStats* find_zone(const std::vector<ZoneStats>& zones, const std::string& name) {
  for (const ZoneStats& z : zones)
    if (z.zone == name) return &z;
  return nullptr;
}

}  // namespace gazeflow::testing
