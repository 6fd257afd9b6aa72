// The optional task timeline: labelled intervals or instants of a session (e.g. "radio
// tuning", "obstacle at t"), and its CSV parser (docs/analytics.md).
#pragma once
#include <cmath>
#include <istream>
#include <string>
#include <vector>

#include "base/status.h"

namespace gazeflow {

struct TaskInterval {
  std::string label;
  double start_s = 0;
  double end_s = NAN;  // NaN = an instantaneous event (reaction time only, no interval stats)
  std::string zone;    // non-empty: the zone whose first glance gives the reaction time

  bool instantaneous() const { return std::isnan(end_s); }
  Status Check() const;  // finite start, end NaN or finite and >= start, a label
};

// CSV with the header `label,start_s,end_s,zone`; end_s and zone may be empty; blank lines
// are skipped; fields are not quoted. Errors read "FILE:LINE: problem".
Status parse_task_timeline(std::istream& in, const std::string& file_name,
                           std::vector<TaskInterval>* tasks);

}  // namespace gazeflow
