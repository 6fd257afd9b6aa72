// Summary statistics of an error sample (mean, median, 90th and 95th percentile, max) and the
// angle difference helper the evaluator uses for yaw/pitch/roll errors.
#pragma once
#include <cmath>
#include <vector>

namespace gazeflow {

struct ErrorStats {
  int count = 0;
  double mean = std::nan(""), median = std::nan(""), p95 = std::nan(""), max = std::nan("");
  double p90 = std::nan("");
};

// Percentiles by linear interpolation between order statistics (numpy's default).
ErrorStats summarize_errors(std::vector<double> values);

// a - b wrapped into (-180, 180] degrees.
double angle_diff_deg(double a, double b);

}  // namespace gazeflow
