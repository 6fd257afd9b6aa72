// CSV helpers shared by the truth and poses tables.
#include "host/io/csv.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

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
  return buf;
}

std::optional<double> parse(const std::string& f) {
  if (f.empty()) return std::nullopt;
  char* end = nullptr;
  double v = std::strtod(f.c_str(), &end);
  // Finite values only: "nan", "inf" and out-of-range literals such as 1e999 (which strtod
  // turns into inf) are not measurements.
  if (*end || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace gazeflow::csv
