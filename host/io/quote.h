// One quoting function per target language: every value gazeflow writes into a shell script, an
// #SBATCH directive, a URL, HTML, CSV, YAML, JSON or a literal list line goes through the one
// function here for that target, so that no value (a path, a name, an option) can become code
// or markup there (docs/guarantees.md, "Text that becomes code").
#pragma once
#include <string>
#include <string_view>

#include "base/status.h"

namespace gazeflow::quote {

// POSIX sh and bash: the value in single quotes, each ' written as '\''. Every byte but NUL
// (which no argv or path can hold) reads back unchanged, newlines included.
std::string shell(std::string_view s);

// An #SBATCH directive's value cannot be quoted safely: sbatch's own tokeniser splits at
// whitespace, takes \ " ' as escapes and quotes, # as the start of a comment, and a newline
// ends the directive (the rest would run as a shell line). So a value is checked, not quoted:
// an error names the option and shows the value C-escaped (one line). A filename pattern
// (--output, --error) may hold no '%' either: we append the only pattern we mean (%a).
enum class SbatchValue { kPlain, kFilename };
Status sbatch_value(std::string_view option, std::string_view value,
                    SbatchValue kind = SbatchValue::kPlain);

// One URL path segment (RFC 3986): every byte but the unreserved A-Z a-z 0-9 - . _ ~ as %HH,
// so '/', ':', '?', '#' and spaces of a name stay inside the segment.
std::string url_segment(std::string_view s);
// A relative link from a '/'-separated relative path: each segment through url_segment, and
// "./" in front, so that no "scheme:" (javascript:, http:) can be read at its start. A path
// starting with '/' stays absolute (a path reference, no scheme either).
std::string relative_url(std::string_view path);

// HTML text and double- or single-quoted attribute values: & < > " ' as entities.
std::string html(std::string_view s);

// One CSV field (RFC 4180): as it is, or in double quotes (each " doubled) when it holds a
// comma, a quote, CR or LF.
std::string csv_field(std::string_view s);

// A YAML double-quoted scalar: \\ \" \n \r \t, \xHH for the other C0 controls and DEL, valid
// UTF-8 kept; a byte that is not UTF-8 (YAML text must be Unicode) becomes \uFFFD.
std::string yaml(std::string_view s);

// A JSON string (quotes included): json::quote (nlohmann), invalid UTF-8 as U+FFFD.
std::string json(std::string_view s);

// C-style escapes for one line of a literal list (docs/formats.md, "Resolved session lists"):
// \\, \n, \t, \r, and \xHH (two lower-case hex digits) for every other byte below 0x20, for
// 0x7f and for each byte that is not part of a valid UTF-8 sequence. The result is one line
// of printable ASCII and UTF-8 text; c_unescape gives back exactly `s`.
std::string c_escape(std::string_view s);
// True when `s` is valid UTF-8 (RFC 3629), i.e. a JSON or YAML string can carry it as it is.
bool is_utf8(std::string_view s);
// The inverse of c_escape. Refuses (false, *error says what) an unknown escape, a \x without
// two hex digits, a trailing backslash and a raw byte below 0x20 or 0x7f (c_escape never
// writes one: such a file was edited or converted, e.g. CRLF).
bool c_unescape(std::string_view s, std::string* out, std::string* error);

}  // namespace gazeflow::quote
