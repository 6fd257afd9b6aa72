// batch.json writer.
#include "host/run/batch_json.h"

#include <map>

#include "host/io/atomic_file.h"
#include "host/io/json.h"
#include "host/run/session_runner.h"

namespace gazeflow {

std::string batch_status(int exit_code) {
  switch (exit_code) {
    case kExitOk: return "done";
    case kExitNoFace: return "no_face";
    case kExitInterrupted:
    case kExitTerminated: return "interrupted";
    default: return "failed";
  }
}

std::string batch_json(const std::vector<BatchEntry>& entries) {
  std::map<std::string, int> counts;
  for (const BatchEntry& e : entries) ++counts[e.status];
  json::JsonWriter w;
  w.begin_object();
  w.key("sessions_total").value(static_cast<int64_t>(entries.size()));
  w.key("by_status").begin_object();
  for (const char* s : {"done", "skipped", "no_face", "failed", "interrupted", "missing"})
    w.key(s).value(counts[s]);
  w.end_object();
  w.key("sessions").begin_array();
  for (const BatchEntry& e : entries) {
    w.begin_object();
    w.key("name").value(e.name);
    w.key("session").value(e.session);
    w.key("status").value(e.status);
    w.key("exit_code").value(e.exit_code);
    w.key("output").value(e.output);
    if (e.has_summary) {
      w.key("frames").value(e.frames);
      w.key("frames_with_pose").value(e.frames_with_pose);
      w.key("init_frame").value(e.init_frame);
      w.key("wall_s").value(e.wall_s);
      w.key("fps").value(e.fps);
    }
    if (!e.error.empty()) w.key("error").value(e.error);
    w.end_object();
  }
  w.end_array();
  w.end_object();
  return w.str();
}

Status write_batch_json(const std::string& path, const std::vector<BatchEntry>& entries) {
  return write_file_atomic(path, batch_json(entries));
}

}  // namespace gazeflow
