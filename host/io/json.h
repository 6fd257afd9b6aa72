// A tiny JSON writer (objects, arrays, numbers, strings; NaN/inf written as null) and a
// minimal reader, for summary.json and eval.json.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "base/status.h"

namespace gazeflow::json {

// Streaming writer that inserts commas, colons and indentation itself:
//   JsonWriter w; w.begin_object().key("init_frame").value(12).end_object(); w.str();
// Misuse (a value without a key inside an object, unbalanced ends) is a programming error
// and is caught by assertions in debug builds.
class JsonWriter {
 public:
  explicit JsonWriter(int indent = 2) : indent_(indent) {}

  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(std::string_view k);
  JsonWriter& value(double v);  // NaN and +-inf become null: JSON has no such numbers
  JsonWriter& value(int v) { return value(static_cast<int64_t>(v)); }
  JsonWriter& value(int64_t v);
  JsonWriter& value(bool v);
  JsonWriter& value(std::string_view v);
  JsonWriter& value(const char* v) { return value(std::string_view(v)); }
  JsonWriter& null();

  // The document so far (complete once every begin_* has its end_*), newline-terminated.
  std::string str() const { return out_ + "\n"; }

 private:
  void before_value();
  void newline();
  struct Level {
    bool object;
    int count = 0;
  };
  int indent_;
  std::string out_;
  std::vector<Level> stack_;
  bool after_key_ = false;
};

// String with JSON escaping (quotes included).
std::string quote(std::string_view s);

// A parsed JSON value. Objects keep their keys sorted (std::map); duplicates keep the last.
struct Value {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  Type type = Type::kNull;
  bool boolean = false;
  double number = 0;
  std::string string;
  std::vector<Value> array;
  std::map<std::string, Value> object;

  bool is_null() const { return type == Type::kNull; }
  bool is_number() const { return type == Type::kNumber; }
  bool is_object() const { return type == Type::kObject; }
  // Member of an object, or nullptr when absent or when this is not an object.
  const Value* find(const std::string& k) const;
};

// Parses a whole document; the error names the byte offset of the problem.
Status parse(std::string_view text, Value* out);
// Reads and parses a file; errors start with the path.
Status parse_file(const std::string& path, Value* out);

}  // namespace gazeflow::json
