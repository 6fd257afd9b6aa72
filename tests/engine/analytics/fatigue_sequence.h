// Hand-written fatigue sequences for the analytics tests: frames with a lid closure, head and
// eye angles at a fixed rate, and a helper that runs the monitor recording the driver state.
#pragma once
#include <vector>

#include <gtest/gtest.h>

#include "tests/engine/analytics/sequence.h"

namespace gazeflow::testing {

// One frame's fatigue inputs; the zone is road_center unless set.
struct Look {
  double closure = 0;
  double head_yaw = 0, head_pitch = 0, eye_yaw = 0, eye_pitch = 0;
  bool face = true;
  std::string zone = "road_center";
};

class FatigueSequence {
 public:
  explicit FatigueSequence(double fps) : fps_(fps) {}

  // Every frame's head yaw gets sway_deg * sin(2 pi t / 1 s) added (default 3 deg), so that a
  // sequence is not still (unresponsive) unless it asks for it with sway(0).
  FatigueSequence& sway(double deg) {
    sway_deg_ = deg;
    return *this;
  }

  FatigueSequence& add(const Look& l) {
    GazeSample s;
    s.frame = size();
    s.time_s = s.frame / fps_;
    s.valid = l.face;
    s.zone = l.face ? l.zone : "";
    s.face = l.face;
    s.closure = l.closure;
    s.eye_open = std::isnan(l.closure) ? NAN : 1 - l.closure;
    if (l.face) {
      s.head_yaw_deg = l.head_yaw + sway_deg_ * std::sin(2 * M_PI * s.time_s);
      s.head_pitch_deg = l.head_pitch;
      if (!std::isnan(l.closure) && l.closure < 0.7)
        s.eye_yaw_deg = l.eye_yaw, s.eye_pitch_deg = l.eye_pitch;
    }
    samples_.push_back(s);
    return *this;
  }
  FatigueSequence& frames(int n, const Look& l) {
    for (int i = 0; i < n; ++i) add(l);
    return *this;
  }
  // n frames at closure c, everything else as in l.
  FatigueSequence& closed(int n, double c = 1.0, Look l = {}) {
    l.closure = c;
    return frames(n, l);
  }
  FatigueSequence& open(int n, Look l = {}) { return closed(n, 0.0, l); }
  // One frame per closure value.
  FatigueSequence& closures(const std::vector<double>& cs, Look l = {}) {
    for (double c : cs) l.closure = c, add(l);
    return *this;
  }
  const std::vector<GazeSample>& samples() const { return samples_; }
  int size() const { return static_cast<int>(samples_.size()); }

 private:
  double fps_;
  double sway_deg_ = 3;
  std::vector<GazeSample> samples_;
};

struct FatigueRun : MonitorRun {
  std::vector<DriverState> states;  // after each sample
};

inline FatigueRun run_fatigue(const FatigueSequence& seq, const AnalyticsOptions& options = {},
                              const std::vector<TaskInterval>& tasks = {}) {
  FatigueRun run;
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
    run.states.push_back(monitor->state());
  }
  std::vector<Event> completed;
  monitor->finish(&completed);
  for (const Event& e : completed) run.completed.push_back({e, -1});
  run.stats = monitor->statistics();
  return run;
}

}  // namespace gazeflow::testing
