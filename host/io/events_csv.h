// events.csv (docs/analytics.md, docs/formats.md): completed distraction events, one row each,
// appended and flushed as they complete so an interrupted run keeps them.
#pragma once
#include <fstream>
#include <string>

#include "base/status.h"
#include "engine/analytics/event.h"

namespace gazeflow {

class EventsWriter {
 public:
  // Creates `path` with its header line, so a session without events still has the file.
  Status open(const std::string& path);
  Status write(const Event& e);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace gazeflow
