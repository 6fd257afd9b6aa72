// Capture -> published latencies of one rig: percentiles over the whole run and over the
// frames since the last status (docs/live.md).
#pragma once
#include <mutex>
#include <vector>

namespace gazeflow {

struct LatencySummary {
  int count = 0;
  double p50_ms = 0, p99_ms = 0, max_ms = 0;  // 0 when count is 0
};

class LatencyStats {
 public:
  void add(double ms);
  LatencySummary total() const;
  // The frames since the last call (the status period), then starts a new period.
  LatencySummary take_recent();

 private:
  static LatencySummary summarise(std::vector<double> v);
  mutable std::mutex mutex_;
  std::vector<double> all_, recent_;
};

}  // namespace gazeflow
