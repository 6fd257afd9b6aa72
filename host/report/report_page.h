// One report page in memory: sections of HTML tables and charts, the Vega-Lite specs and the
// CSV datasets they draw; rendered into a single self-contained HTML file with the chart
// libraries inlined (docs/report.md).
#pragma once
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/status.h"
#include "host/report/csv_dataset.h"

namespace gazeflow::report {

// A block of a section: an HTML fragment (already escaped) or the id of a chart.
struct Block {
  enum class Kind { kHtml, kChart } kind = Kind::kHtml;
  std::string content;
};

struct Section {
  std::string id, title;
  std::vector<Block> blocks;
  Section& html(std::string fragment) {
    blocks.push_back({Block::Kind::kHtml, std::move(fragment)});
    return *this;
  }
  Section& chart(std::string id_) {
    blocks.push_back({Block::Kind::kChart, std::move(id_)});
    return *this;
  }
};

struct Page {
  std::string title, subtitle;
  std::vector<Section> sections;
  std::map<std::string, CsvDataset> datasets;  // referenced by specs as {"name": ...}
  nlohmann::ordered_json charts = nlohmann::ordered_json::object();  // id -> Vega-Lite spec
};

// The whole HTML document. Errors when a chart block names no spec, a spec names no dataset,
// or an embedded asset is missing (a broken build).
Status render_page(const Page& page, std::string* html);

// HTML text and attribute escaping (&, <, >, ", '): quote::html (host/io/quote.h).
std::string escape(const std::string& s);
// A table: header cells and rows of cells (text, escaped here). Columns listed in `numeric`
// are right-aligned.
std::string table(const std::vector<std::string>& header,
                  const std::vector<std::vector<std::string>>& rows,
                  const std::vector<size_t>& numeric = {});
// Fixed decimals with trailing zeros kept, "–" for NaN (what a table cell shows).
std::string cell(double v, int decimals);

}  // namespace gazeflow::report
