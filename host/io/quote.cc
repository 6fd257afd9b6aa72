// The quoting functions of quote.h, one per target language.
#include "host/io/quote.h"

#include "host/io/json.h"

namespace gazeflow::quote {
namespace {

constexpr char kHex[] = "0123456789abcdef";
constexpr char kHexUpper[] = "0123456789ABCDEF";  // RFC 3986 2.1: percent-encodings upper case
constexpr unsigned char kDel = 0x7f;
constexpr unsigned char kFirstPrintable = 0x20;

std::string hex_byte(unsigned char c) { return {kHex[c >> 4], kHex[c & 0xf]}; }

bool is_control(unsigned char c) { return c < kFirstPrintable || c == kDel; }

bool is_continuation(unsigned char c) { return (c & 0xc0) == 0x80; }

// Length of the valid UTF-8 sequence (RFC 3629: no overlong forms, no surrogates, at most
// U+10FFFF) that starts at s[i] with a byte >= 0x80, or 0 when there is none.
size_t utf8_length(std::string_view s, size_t i) {
  const auto at = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = at(i);
  size_t n = 0;
  unsigned char lo = 0x80, hi = 0xbf;  // the range of the second byte
  if (c >= 0xc2 && c <= 0xdf) {
    n = 2;
  } else if (c >= 0xe0 && c <= 0xef) {
    n = 3;
    if (c == 0xe0) lo = 0xa0;
    if (c == 0xed) hi = 0x9f;
  } else if (c >= 0xf0 && c <= 0xf4) {
    n = 4;
    if (c == 0xf0) lo = 0x90;
    if (c == 0xf4) hi = 0x8f;
  } else {
    return 0;
  }
  if (i + n > s.size() || at(i + 1) < lo || at(i + 1) > hi) return 0;
  for (size_t k = 2; k < n; ++k)
    if (!is_continuation(at(i + k))) return 0;
  return n;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::string shell(std::string_view s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

Status sbatch_value(std::string_view option, std::string_view value, SbatchValue kind) {
  const char* what = nullptr;
  for (char ch : value) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') what = "a newline";
    else if (is_control(c)) what = "a control character";
    else if (c == ' ') what = "a space";
    else if (c == '"' || c == '\'' || c == '\\') what = "a quote or backslash";
    else if (c == '#') what = "a '#'";
    else if (c == '%' && kind == SbatchValue::kFilename) what = "a '%' (a Slurm filename pattern)";
    if (what) break;
  }
  if (!what) return Status::Ok();
  return Status::Error(std::string(option) + " \"" + c_escape(value) + "\": holds " + what +
                       ", which cannot be written into an #SBATCH line (docs/scaling.md)");
}

std::string url_segment(std::string_view s) {
  std::string o;
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    const bool unreserved = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
                            (c >= '0' && c <= '9') || c == '-' || c == '.' || c == '_' || c == '~';
    if (unreserved) {
      o += ch;
    } else {
      o += {'%', kHexUpper[c >> 4], kHexUpper[c & 0xf]};
    }
  }
  return o;
}

std::string relative_url(std::string_view path) {
  const bool absolute = !path.empty() && path[0] == '/';
  std::string o = absolute ? "" : "./";
  size_t b = absolute ? 1 : 0;
  if (absolute) o += '/';
  for (;;) {
    const size_t e = path.find('/', b);
    o += url_segment(path.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b));
    if (e == std::string_view::npos) break;
    o += '/';
    b = e + 1;
  }
  return o;
}

std::string html(std::string_view s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string csv_field(std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(s);
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

// The escapes YAML's double-quoted scalars and the C-style lists share: a backslash, the three
// whitespace controls by letter, other controls as \xHH; valid UTF-8 as it is. They differ
// in the double quote (YAML's delimiter) and in a byte that is not UTF-8: YAML text must be
// Unicode (U+FFFD), a list keeps the byte (\xHH).
namespace {

enum class Dialect { kYaml, kList };

void escape_into(std::string_view s, Dialect d, std::string* o) {
  for (size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x80) {
      const size_t n = utf8_length(s, i);
      if (n == 0) {
        *o += d == Dialect::kYaml ? std::string("\\uFFFD") : "\\x" + hex_byte(c);
      } else {
        o->append(s.substr(i, n));
        i += n - 1;
      }
      continue;
    }
    switch (c) {
      case '\\': *o += "\\\\"; break;
      case '\n': *o += "\\n"; break;
      case '\r': *o += "\\r"; break;
      case '\t': *o += "\\t"; break;
      case '"':
        if (d == Dialect::kYaml) {
          *o += "\\\"";
          break;
        }
        [[fallthrough]];
      default:
        if (is_control(c)) *o += "\\x" + hex_byte(c);
        else *o += static_cast<char>(c);
    }
  }
}

}  // namespace

std::string yaml(std::string_view s) {
  std::string o = "\"";
  escape_into(s, Dialect::kYaml, &o);
  return o + "\"";
}

std::string json(std::string_view s) { return json::quote(s); }

std::string c_escape(std::string_view s) {
  std::string o;
  o.reserve(s.size());
  escape_into(s, Dialect::kList, &o);
  return o;
}

bool c_unescape(std::string_view s, std::string* out, std::string* error) {
  std::string o;
  o.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (is_control(c)) {
      *error = "a raw control character (0x" + hex_byte(c) + "): it must be written escaped";
      return false;
    }
    if (c != '\\') {
      o += static_cast<char>(c);
      continue;
    }
    if (++i == s.size()) {
      *error = "a backslash at the end of the line";
      return false;
    }
    switch (s[i]) {
      case '\\': o += '\\'; break;
      case 'n': o += '\n'; break;
      case 't': o += '\t'; break;
      case 'r': o += '\r'; break;
      case 'x': {
        const int h = i + 2 < s.size() ? hex_value(s[i + 1]) : -1;
        const int l = h >= 0 ? hex_value(s[i + 2]) : -1;
        if (l < 0) {
          *error = "\\x without two hex digits";
          return false;
        }
        o += static_cast<char>(h * 16 + l);
        i += 2;
        break;
      }
      default:
        *error = "an unknown escape \\" + c_escape(s.substr(i, 1));
        return false;
    }
  }
  *out = std::move(o);
  return true;
}

bool is_utf8(std::string_view s) {
  for (size_t i = 0; i < s.size();) {
    if (static_cast<unsigned char>(s[i]) < 0x80) {
      ++i;
      continue;
    }
    const size_t n = utf8_length(s, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

}  // namespace gazeflow::quote
