// summary.json and eval.json: a streaming writer and a reader into a plain value tree, both on
// nlohmann-json (numbers to 10 significant digits, NaN/inf written as null).
#pragma once
#include <climits>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "base/status.h"

namespace gazeflow::json {

// Streaming writer; commas, colons and indentation come from nlohmann-json's dump():
//   JsonWriter w; w.begin_object().key("init_frame").value(12).end_object(); w.str();
// Misuse (a value without a key inside an object, unbalanced ends) is a programming error
// and is caught by assertions in debug builds.
class JsonWriter {
 public:
  explicit JsonWriter(int indent = 2);  // indent <= 0: one line
  ~JsonWriter();
  JsonWriter(JsonWriter&&) noexcept;
  JsonWriter& operator=(JsonWriter&&) noexcept;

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

  // The document (complete once every begin_* has its end_*), newline-terminated. Bytes that
  // are not UTF-8 come out as U+FFFD, so the file is always valid JSON.
  std::string str() const;

 private:
  struct Tree;  // keeps <nlohmann/json.hpp> out of this header's many includers
  std::unique_ptr<Tree> t_;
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
  bool operator==(const Value&) const = default;  // same type and content, recursively
  // Member of an object, or nullptr when absent or when this is not an object.
  const Value* find(const std::string& k) const;
};

// Range-checked reads of the numbers in gazeflow's own files (summary.json, batch.json): a
// hand-edited `1e300` is an error, never a cast of an out-of-range double to int (undefined
// behaviour). The ranges are docs/formats.md's; docs/guarantees.md "What readers refuse".
struct IntRange {
  int lo, hi;
  const char* what;  // ends the error: "..., not a frame count"
};
struct RealRange {
  double lo, hi;
  const char* what;
};
inline constexpr IntRange kCount{0, INT_MAX, "a count"};
inline constexpr IntRange kFrameCount{0, INT_MAX, "a frame count"};
inline constexpr IntRange kFrameOrNone{-1, INT_MAX, "a frame number or -1"};  // init_frame
inline constexpr IntRange kExitCode{0, 255, "an exit code"};
inline constexpr RealRange kSeconds{0, std::numeric_limits<double>::max(), "a time in seconds"};
inline constexpr RealRange kRate{0, std::numeric_limits<double>::max(), "a rate"};

// Member `key` of `object` as an int: a finite whole number in `range`. Absent: Ok, and *out
// keeps its value. Anything else is an error starting with `where` (the file, and the entry):
// "ROOT/batch.json: session 's1': 'frames' is 1e+300, not a frame count".
Status get_int(const Value& object, const std::string& key, IntRange range,
               const std::string& where, int* out);
// The same for a real number: finite and in `range`; null reads as NaN (JsonWriter writes NaN
// and infinities as null, e.g. the fps of a run that took no time).
Status get_real(const Value& object, const std::string& key, RealRange range,
                const std::string& where, double* out);
// A number as an error message shows it: the shortest text that reads back the same (1e+300).
std::string shown_number(double v);

// Parses a whole document (RFC 8259; numbers that overflow a double and nesting deeper than
// 200 levels are errors). The error starts "JSON error at byte N" (0-based offset).
Status parse(std::string_view text, Value* out);
// Reads and parses a file; errors start with the path.
Status parse_file(const std::string& path, Value* out);

}  // namespace gazeflow::json
