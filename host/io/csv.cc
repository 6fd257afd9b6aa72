// CSV helpers shared by the truth and poses tables.
#include "host/io/csv.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace gazeflow::csv {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r' && c != '\n') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::string num(double v, int digits) {
  if (std::isnan(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  // Rounding can carry a value next to DBL_MAX past it ("1.797693135e+308" reads as inf, which
  // parse() rejects): such values are written with all their digits.
  if (std::fabs(v) > 1e308 && std::isfinite(v) && !std::isfinite(std::strtod(buf, nullptr)))
    std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::optional<double> parse(const std::string& f) {
  if (f.empty()) return std::nullopt;
  char* end = nullptr;
  double v = std::strtod(f.c_str(), &end);
  // Finite values only: "nan", "inf" and out-of-range literals such as 1e999 (which strtod
  // turns into inf) are not measurements.
  // The whole field: strtod stops at a NUL byte, and "1\0x" is not the number 1.
  if (end != f.c_str() + f.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<int> parse_count(const std::string& f) {
  const std::optional<double> v = parse(f);
  if (!v || !(*v >= 0 && *v <= std::numeric_limits<int>::max() && *v == std::floor(*v)))
    return std::nullopt;
  return static_cast<int>(*v);
}

}  // namespace gazeflow::csv
