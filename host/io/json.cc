// JSON writer and recursive-descent reader (RFC 8259 subset: no surrogate-pair decoding
// beyond passing \u escapes through as UTF-8 of the code unit).
#include "host/io/json.h"

#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace gazeflow::json {

std::string quote(std::string_view s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\r': o += "\\r"; break;
      case '\t': o += "\\t"; break;
      case '\b': o += "\\b"; break;
      case '\f': o += "\\f"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          o += buf;
        } else {
          o += static_cast<char>(c);
        }
    }
  }
  return o + "\"";
}

void JsonWriter::newline() {
  if (indent_ <= 0) return;
  out_ += '\n';
  out_.append(stack_.size() * indent_, ' ');
}

void JsonWriter::before_value() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  assert(stack_.empty() || !stack_.back().object);  // object members need key() first
  if (!stack_.empty()) {
    if (stack_.back().count++ > 0) out_ += ',';
    newline();
  }
}

JsonWriter& JsonWriter::begin_object() {
  before_value();
  out_ += '{';
  stack_.push_back({true});
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  assert(!stack_.empty() && stack_.back().object && !after_key_);
  const bool empty = stack_.back().count == 0;
  stack_.pop_back();
  if (!empty) newline();
  out_ += '}';
  return *this;
}

JsonWriter& JsonWriter::begin_array() {
  before_value();
  out_ += '[';
  stack_.push_back({false});
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  assert(!stack_.empty() && !stack_.back().object);
  const bool empty = stack_.back().count == 0;
  stack_.pop_back();
  if (!empty) newline();
  out_ += ']';
  return *this;
}

JsonWriter& JsonWriter::key(std::string_view k) {
  assert(!stack_.empty() && stack_.back().object && !after_key_);
  if (stack_.back().count++ > 0) out_ += ',';
  newline();
  out_ += quote(k);
  out_ += indent_ > 0 ? ": " : ":";
  after_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::value(double v) {
  if (!std::isfinite(v)) return null();
  before_value();
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);  // %g never prints a bare "." or "inf" here
  out_ += buf;
  return *this;
}

JsonWriter& JsonWriter::value(int64_t v) {
  before_value();
  out_ += std::to_string(v);
  return *this;
}

JsonWriter& JsonWriter::value(bool v) {
  before_value();
  out_ += v ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view v) {
  before_value();
  out_ += quote(v);
  return *this;
}

JsonWriter& JsonWriter::null() {
  before_value();
  out_ += "null";
  return *this;
}

const Value* Value::find(const std::string& k) const {
  if (type != Type::kObject) return nullptr;
  auto it = object.find(k);
  return it == object.end() ? nullptr : &it->second;
}

namespace {

constexpr int kMaxDepth = 200;  // keeps a hostile file from overflowing the stack

class Parser {
 public:
  explicit Parser(std::string_view t) : t_(t) {}

  Status document(Value* v) {
    Status s = value(v, 0);
    if (!s) return s;
    skip_ws();
    if (i_ != t_.size()) return fail("trailing characters after the document");
    return Status::Ok();
  }

 private:
  Status fail(const std::string& what) const {
    return Status::Error("JSON error at byte " + std::to_string(i_) + ": " + what);
  }
  void skip_ws() {
    while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\t' || t_[i_] == '\n' || t_[i_] == '\r'))
      ++i_;
  }
  bool literal(std::string_view w) {
    if (t_.substr(i_, w.size()) != w) return false;
    i_ += w.size();
    return true;
  }

  Status value(Value* v, int depth) {
    if (depth > kMaxDepth) return fail("nesting too deep");
    skip_ws();
    if (i_ >= t_.size()) return fail("unexpected end of input");
    const char c = t_[i_];
    if (c == '{') return object(v, depth);
    if (c == '[') return array(v, depth);
    if (c == '"') {
      v->type = Value::Type::kString;
      return string(&v->string);
    }
    if (literal("true")) { v->type = Value::Type::kBool; v->boolean = true; return Status::Ok(); }
    if (literal("false")) { v->type = Value::Type::kBool; v->boolean = false; return Status::Ok(); }
    if (literal("null")) { v->type = Value::Type::kNull; return Status::Ok(); }
    return number(v);
  }

  Status number(Value* v) {
    const size_t start = i_;
    if (i_ < t_.size() && t_[i_] == '-') ++i_;
    auto digits = [&] {
      size_t n = 0;
      while (i_ < t_.size() && t_[i_] >= '0' && t_[i_] <= '9') ++i_, ++n;
      return n;
    };
    if (digits() == 0) { i_ = start; return fail("expected a value"); }
    if (i_ < t_.size() && t_[i_] == '.' && (++i_, digits() == 0)) return fail("bad number");
    if (i_ < t_.size() && (t_[i_] == 'e' || t_[i_] == 'E')) {
      ++i_;
      if (i_ < t_.size() && (t_[i_] == '+' || t_[i_] == '-')) ++i_;
      if (digits() == 0) return fail("bad number exponent");
    }
    v->type = Value::Type::kNumber;
    v->number = std::strtod(std::string(t_.substr(start, i_ - start)).c_str(), nullptr);
    // 1e999 is valid JSON but no double: strtod makes it inf, which is no measurement (and
    // what JsonWriter writes as null).
    if (!std::isfinite(v->number)) {
      i_ = start;
      return fail("number out of range");
    }
    return Status::Ok();
  }

  Status string(std::string* s) {
    ++i_;  // opening quote
    s->clear();
    while (i_ < t_.size()) {
      const char c = t_[i_++];
      if (c == '"') return Status::Ok();
      if (static_cast<unsigned char>(c) < 0x20) return fail("control character in string");
      if (c != '\\') { *s += c; continue; }
      if (i_ >= t_.size()) break;
      const char e = t_[i_++];
      switch (e) {
        case '"': *s += '"'; break;
        case '\\': *s += '\\'; break;
        case '/': *s += '/'; break;
        case 'b': *s += '\b'; break;
        case 'f': *s += '\f'; break;
        case 'n': *s += '\n'; break;
        case 'r': *s += '\r'; break;
        case 't': *s += '\t'; break;
        case 'u': {
          if (i_ + 4 > t_.size()) return fail("short \\u escape");
          // Exactly four hex digits (strtoul would also take a sign, spaces or "0x").
          unsigned long cp = 0;
          for (int k = 0; k < 4; ++k) {
            const char h = t_[i_ + k];
            const int d = h >= '0' && h <= '9'   ? h - '0'
                          : h >= 'a' && h <= 'f' ? h - 'a' + 10
                          : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                                 : -1;
            if (d < 0) return fail("bad \\u escape");
            cp = cp * 16 + static_cast<unsigned long>(d);
          }
          i_ += 4;
          if (cp < 0x80) {
            *s += static_cast<char>(cp);
          } else if (cp < 0x800) {
            *s += static_cast<char>(0xC0 | (cp >> 6));
            *s += static_cast<char>(0x80 | (cp & 0x3F));
          } else {
            *s += static_cast<char>(0xE0 | (cp >> 12));
            *s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
            *s += static_cast<char>(0x80 | (cp & 0x3F));
          }
          break;
        }
        default: return fail("bad escape in string");
      }
    }
    return fail("unterminated string");
  }

  Status array(Value* v, int depth) {
    ++i_;
    v->type = Value::Type::kArray;
    skip_ws();
    if (i_ < t_.size() && t_[i_] == ']') { ++i_; return Status::Ok(); }
    while (true) {
      v->array.emplace_back();
      Status s = value(&v->array.back(), depth + 1);
      if (!s) return s;
      skip_ws();
      if (i_ < t_.size() && t_[i_] == ',') { ++i_; continue; }
      if (i_ < t_.size() && t_[i_] == ']') { ++i_; return Status::Ok(); }
      return fail("expected ',' or ']'");
    }
  }

  Status object(Value* v, int depth) {
    ++i_;
    v->type = Value::Type::kObject;
    skip_ws();
    if (i_ < t_.size() && t_[i_] == '}') { ++i_; return Status::Ok(); }
    while (true) {
      skip_ws();
      if (i_ >= t_.size() || t_[i_] != '"') return fail("expected a string key");
      std::string k;
      Status s = string(&k);
      if (!s) return s;
      skip_ws();
      if (i_ >= t_.size() || t_[i_] != ':') return fail("expected ':'");
      ++i_;
      Value member;
      if (!(s = value(&member, depth + 1))) return s;
      v->object[k] = std::move(member);
      skip_ws();
      if (i_ < t_.size() && t_[i_] == ',') { ++i_; continue; }
      if (i_ < t_.size() && t_[i_] == '}') { ++i_; return Status::Ok(); }
      return fail("expected ',' or '}'");
    }
  }

  std::string_view t_;
  size_t i_ = 0;
};

}  // namespace

Status parse(std::string_view text, Value* out) {
  *out = Value();
  return Parser(text).document(out);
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
