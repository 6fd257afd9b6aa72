// events.csv rows (format_event_csv_row, write_events_csv).
#include "engine/analytics/event.h"

#include <cstdio>

namespace gazeflow {
namespace {

// Sized by snprintf itself: %.6f of a large value has hundreds of digits (a fixed buffer
// cut them, and the row no longer read back as written; found by perf/fuzz events_csv).
std::string number(double v) {
  if (std::isnan(v)) return "";
  const int n = std::snprintf(nullptr, 0, "%.6f", v);
  std::string s(static_cast<size_t>(n), '\0');
  std::snprintf(s.data(), s.size() + 1, "%.6f", v);
  return s;
}

// Zone names come from the user's zones file: quote the rare one that needs it.
std::string field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

std::string format_event_csv_row(const Event& e) {
  return std::to_string(e.start_frame) + ',' + number(e.start_s) + ',' +
         std::to_string(e.end_frame) + ',' + number(e.end_s) + ',' + field(e.kind) + ',' +
         field(e.zone) + ',' + number(e.value);
}

void write_events_csv(std::ostream& out, const std::vector<Event>& events) {
  out << kEventsCsvHeader << '\n';
  for (const Event& e : events) out << format_event_csv_row(e) << '\n';
}

}  // namespace gazeflow
