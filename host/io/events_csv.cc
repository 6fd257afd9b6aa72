// events.csv writer and reader.
#include "host/io/events_csv.h"

#include <algorithm>
#include <fstream>
#include <iterator>

#include "host/io/csv.h"

namespace gazeflow {

Status EventsWriter::open(const std::string& path) { return file_.open(path, kEventsCsvHeader); }

Status EventsWriter::write(const Event& e) { return file_.append(format_event_csv_row(e)); }

Status read_events_csv(const std::string& path, std::vector<Event>* events) {
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open");
  return read_events_csv(in, path, events);
}

Status read_events_csv(std::istream& in, const std::string& name, std::vector<Event>* events) {
  std::string line;
  if (!std::getline(in, line)) return Status::Error(name + ": empty file");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != kEventsCsvHeader)
    return Status::Error(name + ": header must be '" + std::string(kEventsCsvHeader) + "'");
  events->clear();
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::string where = name + ":" + std::to_string(lineno) + ": ";
    // Zone names hold no separators or quotes (zones_yaml.cc), so no field is quoted.
    const auto f = csv::split(line);
    if (f.size() != 7) return Status::Error(where + "expected 7 columns");
    Event e;
    const auto start_frame = csv::parse_count(f[0]), end_frame = csv::parse_count(f[2]);
    const auto start_s = csv::parse(f[1]), end_s = csv::parse(f[3]), value = csv::parse(f[6]);
    if (!start_frame || !end_frame)
      return Status::Error(where + "start_frame and end_frame must be whole numbers >= 0");
    if (!start_s || !end_s) return Status::Error(where + "bad number in start_s or end_s");
    if (*end_frame < *start_frame || *end_s < *start_s)
      return Status::Error(where + "the event ends before it starts");
    if (std::find(std::begin(event_kind::kAll), std::end(event_kind::kAll), f[4]) ==
        std::end(event_kind::kAll))
      return Status::Error(where + "unknown kind '" + f[4] + "'");
    if (f[5].find('"') != std::string::npos)
      return Status::Error(where + "zone '" + f[5] + "' holds a quote (no zone name does)");
    e.start_frame = *start_frame;
    e.start_s = *start_s;
    e.end_frame = *end_frame;
    e.end_s = *end_s;
    e.kind = f[4];
    e.zone = f[5];
    e.value = value ? *value : NAN;  // empty when the kind has no value
    events->push_back(std::move(e));
  }
  return Status::Ok();
}

}  // namespace gazeflow
