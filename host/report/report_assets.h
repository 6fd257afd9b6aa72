// The report's embedded files (host/report/web/report.css, report.js, and the browser bundles
// of Vega, Vega-Lite and vega-embed from npm), built into the binary: a report is written
// without network or npm at run time.
#pragma once
#include <optional>
#include <string_view>

namespace gazeflow {

// The file called `name` ("vega.min.js", "report.js", ...), or nullopt.
std::optional<std::string_view> report_asset(std::string_view name);

}  // namespace gazeflow
