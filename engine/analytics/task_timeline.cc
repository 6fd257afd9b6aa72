// TaskInterval::Check and the task timeline CSV parser.
#include "engine/analytics/task_timeline.h"

#include <charconv>

namespace gazeflow {
namespace {

constexpr const char* kHeader = "label,start_s,end_s,zone";

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  size_t from = 0;
  for (size_t comma; (comma = line.find(',', from)) != std::string::npos; from = comma + 1)
    fields.push_back(trim(line.substr(from, comma - from)));
  fields.push_back(trim(line.substr(from)));
  return fields;
}

bool parse_number(const std::string& s, double* v) {
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, *v);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(*v);
}

}  // namespace

Status TaskInterval::Check() const {
  if (label.empty()) return Status::Error("task without a label");
  if (!std::isfinite(start_s)) return Status::Error("task '" + label + "': start_s is not finite");
  if (!std::isnan(end_s) && !(std::isfinite(end_s) && end_s >= start_s))
    return Status::Error("task '" + label + "': end_s must be empty or a number >= start_s");
  return Status::Ok();
}

Status parse_task_timeline(std::istream& in, const std::string& file_name,
                           std::vector<TaskInterval>* tasks) {
  std::vector<TaskInterval> parsed;
  std::string line;
  int n = 0;
  auto error = [&](const std::string& problem) {
    return Status::Error(file_name + ":" + std::to_string(n) + ": " + problem);
  };
  bool header = false;
  while (std::getline(in, line)) {
    ++n;
    if (n == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // spreadsheet BOM
    if (trim(line).empty()) continue;
    const std::vector<std::string> f = split(line);
    if (!header) {
      if (f != split(kHeader))
        return error("expected the header '" + std::string(kHeader) + "', got '" + trim(line) +
                     "'");
      header = true;
      continue;
    }
    if (f.size() != 4) return error("expected 4 fields, got " + std::to_string(f.size()));
    TaskInterval t;
    t.label = f[0];
    t.zone = f[3];
    if (t.label.empty()) return error("empty label");
    if (!parse_number(f[1], &t.start_s))
      return error("start_s '" + f[1] + "' is not a finite number");
    if (!f[2].empty() && !parse_number(f[2], &t.end_s))
      return error("end_s '" + f[2] + "' is not a finite number");
    if (t.end_s < t.start_s) return error("end_s " + f[2] + " is before start_s " + f[1]);
    parsed.push_back(t);
  }
  if (in.bad()) return Status::Error(file_name + ": read error");
  if (!header)
    return Status::Error(file_name + ":1: empty file, expected the header '" + kHeader + "'");
  *tasks = std::move(parsed);
  return Status::Ok();
}

}  // namespace gazeflow
