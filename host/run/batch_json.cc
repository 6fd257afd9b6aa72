// batch.json writer and reader.
#include "host/run/batch_json.h"

#include <cmath>
#include <map>

#include "host/io/atomic_file.h"
#include "host/io/json.h"
#include "host/run/session_runner.h"

namespace gazeflow {
namespace {

double number(const json::Value* v) { return v && v->is_number() ? v->number : std::nan(""); }

std::string text(const json::Value* v) {
  return v && v->type == json::Value::Type::kString ? v->string : "";
}

}  // namespace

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

BatchEntry batch_entry_of(const json::Value& e) {
  BatchEntry b;
  b.name = text(e.find("name"));
  b.session = text(e.find("session"));
  b.status = text(e.find("status"));
  const double code = number(e.find("exit_code"));
  b.exit_code = std::isnan(code) ? 1 : static_cast<int>(code);
  b.output = text(e.find("output"));
  b.error = text(e.find("error"));
  if (e.find("frames")) {
    b.has_summary = true;
    b.frames = static_cast<int>(number(e.find("frames")));
    b.frames_with_pose = static_cast<int>(number(e.find("frames_with_pose")));
    const double init = number(e.find("init_frame"));
    b.init_frame = std::isnan(init) ? -1 : static_cast<int>(init);
    b.wall_s = number(e.find("wall_s"));
    b.fps = number(e.find("fps"));
  }
  return b;
}

Status read_batch_json(const std::string& path, std::vector<BatchEntry>* entries) {
  json::Value doc;
  if (Status s = json::parse_file(path, &doc); !s.ok()) return s;
  const json::Value* list = doc.find("sessions");
  if (!list || list->type != json::Value::Type::kArray)
    return Status::Error(path + ": no 'sessions' array (is it a gazeflow batch.json?)");
  entries->clear();
  for (const json::Value& e : list->array) {
    if (!e.is_object()) return Status::Error(path + ": an entry of 'sessions' is not an object");
    entries->push_back(batch_entry_of(e));
  }
  return Status::Ok();
}

Status write_batch_json(const std::string& path, const std::vector<BatchEntry>& entries) {
  return write_file_atomic(path, batch_json(entries));
}

}  // namespace gazeflow
