// A table of values for the charts, carried in the page as CSV text (a third of the size of
// JSON rows) with the type of each column, which report.js hands to Vega's CSV reader.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace gazeflow::report {

class CsvDataset {
 public:
  enum class Type { kNumber, kString };
  CsvDataset() = default;
  explicit CsvDataset(std::vector<std::pair<std::string, Type>> columns);

  // One row; cells from num() and str() below, one per column.
  void add_row(const std::vector<std::string>& cells);
  size_t rows() const { return rows_; }
  const std::string& csv() const { return csv_; }
  const std::vector<std::pair<std::string, Type>>& columns() const { return columns_; }

  // A number with at most `decimals` decimals, trailing zeros dropped; empty (null in the
  // chart: a gap in a line) for NaN or infinity.
  static std::string num(double v, int decimals);
  // Text with the CSV quoting Vega's reader expects when it holds a comma, quote or newline.
  static std::string str(const std::string& s);

 private:
  std::vector<std::pair<std::string, Type>> columns_;
  std::string csv_;
  size_t rows_ = 0;
};

}  // namespace gazeflow::report
