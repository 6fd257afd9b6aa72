// analyse_offline: the live monitor over a recorded sequence.
#include "engine/analytics/analyse_offline.h"

#include "engine/analytics/distraction_monitor.h"

namespace gazeflow {

Status analyse_offline(const std::vector<GazeSample>& samples, const AnalyticsOptions& options,
                       const std::vector<TaskInterval>& tasks, std::vector<Event>* events,
                       SessionStatistics* stats) {
  events->clear();
  std::unique_ptr<DistractionMonitor> monitor;
  if (Status s = DistractionMonitor::Create(options, tasks, &monitor); !s.ok()) return s;
  for (const GazeSample& sample : samples)
    if (Status s = monitor->add(sample, events, nullptr); !s.ok()) return s;
  monitor->finish(events);
  if (stats) *stats = monitor->statistics();
  return Status::Ok();
}

}  // namespace gazeflow
