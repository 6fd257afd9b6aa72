// events.csv writer.
#include "host/io/events_csv.h"

namespace gazeflow {

Status EventsWriter::open(const std::string& path) {
  path_ = path;
  out_.open(path, std::ios::trunc);
  if (!out_) return Status::Error(path + ": cannot open for writing");
  out_ << kEventsCsvHeader << '\n';
  out_.flush();
  return out_ ? Status::Ok() : Status::Error(path + ": write failed");
}

Status EventsWriter::write(const Event& e) {
  if (!out_.is_open()) return Status::Error(path_ + ": not open");
  out_ << format_event_csv_row(e) << '\n';
  out_.flush();
  return out_ ? Status::Ok() : Status::Error(path_ + ": write failed");
}

}  // namespace gazeflow
