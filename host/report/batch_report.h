// The overview page of a batch (`gazeflow report --batch ROOT`): one row per session of
// ROOT/batch.json with its status, speed, PRC, PERCLOS, fatigue counts and events, linked to the session's own report.
#pragma once
#include <string>
#include <vector>

#include "host/io/json.h"
#include "host/report/report_page.h"
#include "host/run/batch_json.h"

namespace gazeflow::report {

struct BatchSession {
  BatchEntry entry;
  bool have_summary = false;
  json::Value summary;  // ROOT/NAME/summary.json of a finished session
  std::string link;     // its report.html relative to the overview page, or empty
};

Page batch_page(const std::string& root, const std::vector<BatchSession>& sessions);

}  // namespace gazeflow::report
