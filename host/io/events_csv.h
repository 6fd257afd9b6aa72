// events.csv (docs/analytics.md, docs/formats.md): completed distraction events, one row each,
// appended as whole rows as they complete, so an interrupted run keeps them; and its reader.
#pragma once
#include <istream>
#include <string>
#include <vector>

#include "base/status.h"
#include "engine/analytics/event.h"
#include "host/io/row_file.h"

namespace gazeflow {

class EventsWriter {
 public:
  // Creates `path` with its header line, so a session without events still has the file.
  Status open(const std::string& path);
  Status write(const Event& e);
  Status close() { return file_.close(); }
  const std::string& path() const { return file_.path(); }

 private:
  RowFile file_;  // whole rows only
};

// Reads an events.csv written by EventsWriter (or write_events_csv). Errors name the file and
// line: "events.csv:4: unknown kind 'nap'".
Status read_events_csv(const std::string& path, std::vector<Event>* events);
Status read_events_csv(std::istream& in, const std::string& name, std::vector<Event>* events);

}  // namespace gazeflow
