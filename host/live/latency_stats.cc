// Latency percentiles (nearest rank).
#include "host/live/latency_stats.h"

#include <algorithm>
#include <cmath>

namespace gazeflow {

void LatencyStats::add(double ms) {
  std::lock_guard<std::mutex> lock(mutex_);
  all_.push_back(ms);
  recent_.push_back(ms);
}

LatencySummary LatencyStats::total() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return summarise(all_);
}

LatencySummary LatencyStats::take_recent() {
  std::vector<double> v;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    v.swap(recent_);
  }
  return summarise(std::move(v));
}

LatencySummary LatencyStats::summarise(std::vector<double> v) {
  LatencySummary s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto rank = [&](double p) {
    const size_t i = static_cast<size_t>(std::ceil(p * v.size()));
    return v[std::min(v.size() - 1, i == 0 ? 0 : i - 1)];
  };
  s.p50_ms = rank(0.50);
  s.p99_ms = rank(0.99);
  s.max_ms = v.back();
  return s;
}

}  // namespace gazeflow
