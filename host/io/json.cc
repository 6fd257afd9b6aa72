// JsonWriter builds an nlohmann::ordered_json (members in the order written) and dumps it;
// the reader is a SAX handler that fills json::Value directly, with a depth limit.
#include "host/io/json.h"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace gazeflow::json {

using Ordered = nlohmann::ordered_json;

struct JsonWriter::Tree {
  int indent;
  Ordered root;
  std::vector<Ordered*> open;  // containers not yet ended, innermost last
  std::string key;
  bool after_key = false;

  // Adds v where the writer stands and returns it (for begin_*). Pointers to open containers
  // stay valid: only the innermost one grows while it is open.
  Ordered* put(Ordered v) {
    if (open.empty()) {
      root = std::move(v);
      return &root;
    }
    Ordered& top = *open.back();
    if (top.is_object()) {
      assert(after_key);  // object members need key() first
      after_key = false;
      Ordered& slot = top[key];
      slot = std::move(v);
      return &slot;
    }
    top.push_back(std::move(v));
    return &top.back();
  }
};

JsonWriter::JsonWriter(int indent) : t_(std::make_unique<Tree>()) { t_->indent = indent; }
JsonWriter::~JsonWriter() = default;
JsonWriter::JsonWriter(JsonWriter&&) noexcept = default;
JsonWriter& JsonWriter::operator=(JsonWriter&&) noexcept = default;

JsonWriter& JsonWriter::begin_object() {
  t_->open.push_back(t_->put(Ordered::object()));
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  assert(!t_->open.empty() && t_->open.back()->is_object() && !t_->after_key);
  t_->open.pop_back();
  return *this;
}

JsonWriter& JsonWriter::begin_array() {
  t_->open.push_back(t_->put(Ordered::array()));
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  assert(!t_->open.empty() && t_->open.back()->is_array());
  t_->open.pop_back();
  return *this;
}

JsonWriter& JsonWriter::key(std::string_view k) {
  assert(!t_->open.empty() && t_->open.back()->is_object() && !t_->after_key);
  t_->key.assign(k);
  t_->after_key = true;
  return *this;
}

JsonWriter& JsonWriter::value(double v) {
  if (!std::isfinite(v)) return null();
  // 10 significant digits: far below any measurement's noise, and the files stay readable
  // (dump() writes the shortest text that reads back as the rounded double).
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  t_->put(std::strtod(buf, nullptr));
  return *this;
}

JsonWriter& JsonWriter::value(int64_t v) {
  t_->put(v);
  return *this;
}

JsonWriter& JsonWriter::value(bool v) {
  t_->put(v);
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view v) {
  t_->put(std::string(v));
  return *this;
}

JsonWriter& JsonWriter::null() {
  t_->put(nullptr);
  return *this;
}

std::string JsonWriter::str() const {
  assert(t_->open.empty());
  return t_->root.dump(t_->indent > 0 ? t_->indent : -1, ' ', false,
                       Ordered::error_handler_t::replace) +
         "\n";
}

std::string quote(std::string_view s) {
  return Ordered(std::string(s)).dump(-1, ' ', false, Ordered::error_handler_t::replace);
}

const Value* Value::find(const std::string& k) const {
  if (type != Type::kObject) return nullptr;
  auto it = object.find(k);
  return it == object.end() ? nullptr : &it->second;
}

namespace {

constexpr int kMaxDepth = 200;  // Value's destructor recurses: a hostile file must not nest deeper

// Offset of the bracket that opens level `depth` (1-based), skipping strings; the SAX
// interface reports no position outside parse_error.
size_t offset_of_depth(std::string_view t, int depth) {
  int d = 0;
  bool in_string = false;
  for (size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++d == depth) return i;
    } else if (c == ']' || c == '}') {
      --d;
    }
  }
  return t.size();
}

class ValueBuilder : public nlohmann::json_sax<nlohmann::json> {
 public:
  ValueBuilder(std::string_view text, Value* root) : text_(text), root_(root) {}

  const std::string& error() const { return error_; }

  bool null() override { return put(Value()) != nullptr; }
  bool boolean(bool b) override {
    Value v;
    v.type = Value::Type::kBool;
    v.boolean = b;
    return put(std::move(v)) != nullptr;
  }
  bool number_integer(number_integer_t n) override { return number(static_cast<double>(n)); }
  bool number_unsigned(number_unsigned_t n) override { return number(static_cast<double>(n)); }
  // Overflowing numbers (1e999) never get here: the parser reports them as errors.
  bool number_float(number_float_t n, const string_t&) override { return number(n); }
  bool string(string_t& s) override {
    Value v;
    v.type = Value::Type::kString;
    v.string = std::move(s);
    return put(std::move(v)) != nullptr;
  }
  bool binary(binary_t&) override { return false; }  // only CBOR & co. have binary values
  bool start_object(std::size_t) override { return open(Value::Type::kObject); }
  bool key(string_t& k) override {
    key_ = std::move(k);
    return true;
  }
  bool end_object() override {
    open_.pop_back();
    return true;
  }
  bool start_array(std::size_t) override { return open(Value::Type::kArray); }
  bool end_array() override {
    open_.pop_back();
    return true;
  }

  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& ex) override {
    // position counts the characters read, the bad one included; nlohmann's what() reads
    // "[json.exception.parse_error.101] parse error at line 1, column 13: syntax error ...".
    // Its line and column are those after the last character read (a newline gives
    // "line 4, column 0"), so they are counted here from the offset instead.
    std::string what = ex.what();
    if (size_t p = what.find("] "); p != std::string::npos) what.erase(0, p + 2);
    if (what.rfind("parse error at ", 0) == 0) {
      const size_t colon = what.find(": ");
      what.erase(0, colon == std::string::npos ? what.size() : colon + 2);
    }
    fail(std::min(position > 0 ? position - 1 : 0, text_.size()), what);
    return false;
  }

 private:
  void fail(size_t byte, const std::string& what) {
    const std::string_view before = text_.substr(0, byte);
    const size_t line = 1 + std::count(before.begin(), before.end(), '\n');
    const size_t nl = before.rfind('\n');
    const size_t column = byte - (nl == std::string_view::npos ? 0 : nl + 1) + 1;
    error_ = "JSON error at byte " + std::to_string(byte) + " (line " + std::to_string(line) +
             ", column " + std::to_string(column) + "): " + what;
  }

  bool number(double n) {
    Value v;
    v.type = Value::Type::kNumber;
    v.number = n;
    return put(std::move(v)) != nullptr;
  }

  bool open(Value::Type type) {
    if (static_cast<int>(open_.size()) >= kMaxDepth) {
      fail(offset_of_depth(text_, kMaxDepth + 1),
           "nesting deeper than " + std::to_string(kMaxDepth) + " levels");
      return false;
    }
    Value v;
    v.type = type;
    Value* slot = put(std::move(v));
    open_.push_back(slot);
    return true;
  }

  // Pointers in open_ stay valid: only the innermost container grows while it is open.
  Value* put(Value v) {
    if (open_.empty()) {
      *root_ = std::move(v);
      return root_;
    }
    Value& top = *open_.back();
    if (top.type == Value::Type::kObject) {
      Value& slot = top.object[key_];
      slot = std::move(v);
      return &slot;
    }
    top.array.push_back(std::move(v));
    return &top.array.back();
  }

  std::string_view text_;
  Value* root_;
  std::vector<Value*> open_;
  std::string key_;
  std::string error_;
};

}  // namespace

std::string shown_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

namespace {

std::string type_name(const Value& v) {
  switch (v.type) {
    case Value::Type::kNull: return "null";
    case Value::Type::kBool: return v.boolean ? "true" : "false";
    case Value::Type::kNumber: return shown_number(v.number);
    case Value::Type::kString: return "a string";
    case Value::Type::kArray: return "an array";
    case Value::Type::kObject: return "an object";
  }
  return "?";
}

Status out_of_range(const std::string& where, const std::string& key, const Value& v,
                    const char* what) {
  return Status::Error(where + ": '" + key + "' is " + type_name(v) + ", not " + what);
}

}  // namespace

Status get_int(const Value& object, const std::string& key, IntRange range,
               const std::string& where, int* out) {
  const Value* v = object.find(key);
  if (!v) return Status::Ok();
  // The comparisons are in double, where every int is exact; NaN fails them all.
  if (!v->is_number() || !(v->number >= range.lo && v->number <= range.hi) ||
      v->number != std::floor(v->number))
    return out_of_range(where, key, *v, range.what);
  *out = static_cast<int>(v->number);
  return Status::Ok();
}

Status get_real(const Value& object, const std::string& key, RealRange range,
                const std::string& where, double* out) {
  const Value* v = object.find(key);
  if (!v) return Status::Ok();
  if (v->is_null()) {
    *out = std::nan("");
    return Status::Ok();
  }
  if (!v->is_number() || !(v->number >= range.lo && v->number <= range.hi))
    return out_of_range(where, key, *v, range.what);
  *out = v->number;
  return Status::Ok();
}

Status parse(std::string_view text, Value* out) {
  *out = Value();
  ValueBuilder builder(text, out);
  if (nlohmann::json::sax_parse(text, &builder)) return Status::Ok();
  *out = Value();
  return Status::Error(builder.error().empty() ? "JSON error at byte 0: not parsed"
                                               : builder.error());
}

Status parse_file(const std::string& path, Value* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  Status s = parse(ss.str(), out);
  if (!s) return Status::Error(path + ": " + s.message());
  return Status::Ok();
}

}  // namespace gazeflow::json
