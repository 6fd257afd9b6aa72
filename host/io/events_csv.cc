// events.csv writer.
#include "host/io/events_csv.h"

namespace gazeflow {

Status EventsWriter::open(const std::string& path) { return file_.open(path, kEventsCsvHeader); }

Status EventsWriter::write(const Event& e) { return file_.append(format_event_csv_row(e)); }

}  // namespace gazeflow
