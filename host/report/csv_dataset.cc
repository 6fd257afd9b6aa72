// CSV datasets of the report's charts.
#include "host/report/csv_dataset.h"

#include <cassert>
#include <cmath>
#include <cstdio>

namespace gazeflow::report {

CsvDataset::CsvDataset(std::vector<std::pair<std::string, Type>> columns)
    : columns_(std::move(columns)) {
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (i) csv_ += ',';
    csv_ += str(columns_[i].first);
  }
  csv_ += '\n';
}

void CsvDataset::add_row(const std::vector<std::string>& cells) {
  assert(cells.size() == columns_.size());
  for (size_t i = 0; i < cells.size(); ++i) {
    if (i) csv_ += ',';
    csv_ += cells[i];
  }
  csv_ += '\n';
  ++rows_;
}

std::string CsvDataset::num(double v, int decimals) {
  if (!std::isfinite(v)) return "";
  std::string s(static_cast<size_t>(std::snprintf(nullptr, 0, "%.*f", decimals, v)), '\0');
  std::snprintf(s.data(), s.size() + 1, "%.*f", decimals, v);  // sized: 1e300 has 300 digits
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

std::string CsvDataset::str(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

}  // namespace gazeflow::report
