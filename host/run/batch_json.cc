// batch.json writer and reader.
#include "host/run/batch_json.h"

#include "host/io/quote.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <utility>

#include "host/io/atomic_file.h"
#include "host/io/json.h"
#include "host/run/session_runner.h"

namespace gazeflow {
namespace {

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
    // JSON holds Unicode only: a folder name that is not UTF-8 (U+FFFD in "name") travels
    // C-escaped as well, so that readers find the folder (docs/formats.md).
    if (!quote::is_utf8(e.name)) w.key("name_bytes").value(quote::c_escape(e.name));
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

Status run_numbers_of(const json::Value& v, const std::string& where, BatchEntry* e) {
  if (!v.find("frames")) return Status::Ok();
  e->has_summary = true;
  const json::Value* init = v.find("init_frame");
  if (init && init->is_null()) e->init_frame = -1;  // a summary's "no model", as eval reads it
  for (const auto& [key, out] : {std::pair<const char*, int*>{"frames", &e->frames},
                                 {"frames_with_pose", &e->frames_with_pose}})
    if (Status s = json::get_int(v, key, json::kFrameCount, where, out); !s.ok()) return s;
  if (init && !init->is_null())
    if (Status s = json::get_int(v, "init_frame", json::kFrameOrNone, where, &e->init_frame);
        !s.ok())
      return s;
  if (Status s = json::get_real(v, "wall_s", json::kSeconds, where, &e->wall_s); !s.ok()) return s;
  return json::get_real(v, "fps", json::kRate, where, &e->fps);
}

Status batch_entry_of(const json::Value& e, const std::string& where, BatchEntry* out) {
  BatchEntry b;
  b.name = text(e.find("name"));
  if (const json::Value* bytes = e.find("name_bytes")) {
    std::string name, why;
    if (bytes->type != json::Value::Type::kString || !quote::c_unescape(bytes->string, &name, &why))
      return Status::Error(where + ": session '" + b.name + "': 'name_bytes' is not a C-escaped name" +
                           (why.empty() ? "" : " (" + why + ")"));
    b.name = name;
  }
  b.session = text(e.find("session"));
  b.status = text(e.find("status"));
  b.exit_code = 1;  // an entry without one did not end well
  b.output = text(e.find("output"));
  b.error = text(e.find("error"));
  const std::string entry = where + ": session '" + b.name + "'";
  if (Status s = json::get_int(e, "exit_code", json::kExitCode, entry, &b.exit_code); !s.ok())
    return s;
  if (Status s = run_numbers_of(e, entry, &b); !s.ok()) return s;
  *out = std::move(b);
  return Status::Ok();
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
    BatchEntry b;
    if (Status s = batch_entry_of(e, path, &b); !s.ok()) return s;
    entries->push_back(std::move(b));
  }
  return Status::Ok();
}

Status check_replaceable_batch_json(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (!fs::exists(st)) return Status::Ok();
  json::Value doc;
  if (!fs::is_regular_file(st) || !json::parse_file(path, &doc).ok() || !doc.find("sessions"))
    return Status::Error(path + ": exists and is not a batch.json gazeflow wrote: not "
                         "overwritten (choose another -o or --batch-json)");
  return Status::Ok();
}

Status write_batch_json(const std::string& path, const std::vector<BatchEntry>& entries) {
  return write_file_atomic(path, batch_json(entries));
}

}  // namespace gazeflow
