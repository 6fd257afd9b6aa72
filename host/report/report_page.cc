// Rendering a report page into one HTML file.
#include "host/report/report_page.h"

#include <cmath>
#include <cstdio>
#include <set>

#include "host/io/quote.h"
#include "host/report/report_assets.h"

namespace gazeflow::report {
namespace {

using nlohmann::ordered_json;

// Every {"name": ...} data reference in a spec, however deeply nested (layers, concats).
void data_names(const ordered_json& j, std::set<std::string>* names) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key() == "data" && it->is_object() && it->contains("name") && (*it)["name"].is_string())
        names->insert((*it)["name"].get<std::string>());
      data_names(*it, names);
    }
  } else if (j.is_array()) {
    for (const auto& e : j) data_names(e, names);
  }
}

// JSON for a <script type="application/json"> element: '<' written as \u003c, so that no
// "</script>" or "<!--" in a zone name or path can end the element early.
std::string script_json(const ordered_json& j) {
  const std::string s = j.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
  std::string o;
  o.reserve(s.size());
  for (char c : s) o += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return o;
}

Status asset(const char* name, std::string* out) {
  const auto a = report_asset(name);
  if (!a) return Status::Error(std::string("report asset ") + name + " is not in this build");
  // Inlined as a <script> or <style> body, which must not contain its own end tag.
  if (a->find("</script") != std::string_view::npos || a->find("</style") != std::string_view::npos)
    return Status::Error(std::string("report asset ") + name + " contains an end tag");
  *out = std::string(*a);
  return Status::Ok();
}

// "Vega 5.33.1, Vega-Lite 5.23.0 and vega-embed 6.29.0", from the package.json the build
// installed them by, so the page names what it really carries.
std::string library_versions() {
  const auto pkg = report_asset("package.json");
  const auto j = pkg ? ordered_json::parse(*pkg, nullptr, false) : ordered_json();
  auto version = [&](const char* name) -> std::string {
    if (!j.is_object() || !j.contains("dependencies") || !j["dependencies"].contains(name))
      return "";
    return " " + j["dependencies"][name].get<std::string>();
  };
  return "Vega" + version("vega") + ", Vega-Lite" + version("vega-lite") + " and vega-embed" +
         version("vega-embed");
}

}  // namespace

std::string escape(const std::string& s) { return quote::html(s); }

std::string table(const std::vector<std::string>& header,
                  const std::vector<std::vector<std::string>>& rows,
                  const std::vector<size_t>& numeric) {
  const std::set<size_t> num(numeric.begin(), numeric.end());
  std::string h = "<table><thead><tr>";
  for (const auto& c : header) h += "<th>" + escape(c) + "</th>";
  h += "</tr></thead><tbody>";
  for (const auto& r : rows) {
    h += "<tr>";
    for (size_t i = 0; i < r.size(); ++i)
      h += (num.count(i) ? "<td class=\"num\">" : "<td>") + escape(r[i]) + "</td>";
    h += "</tr>";
  }
  return h + "</tbody></table>";
}

std::string cell(double v, int decimals) {
  if (!std::isfinite(v)) return "–";
  std::string s(static_cast<size_t>(std::snprintf(nullptr, 0, "%.*f", decimals, v)), '\0');
  std::snprintf(s.data(), s.size() + 1, "%.*f", decimals, v);  // sized: 1e300 has 300 digits
  return s;
}

Status render_page(const Page& page, std::string* html) {
  std::set<std::string> used;
  for (const Section& s : page.sections)
    for (const Block& b : s.blocks)
      if (b.kind == Block::Kind::kChart) {
        if (!page.charts.contains(b.content))
          return Status::Error("report: no chart spec '" + b.content + "'");
        data_names(page.charts[b.content], &used);
      }
  for (const std::string& n : used)
    if (!page.datasets.count(n)) return Status::Error("report: no dataset '" + n + "'");

  ordered_json data = {{"charts", page.charts}, {"datasets", ordered_json::object()}};
  for (const auto& [name, d] : page.datasets) {
    if (!used.count(name)) continue;  // only what a chart draws travels in the file
    ordered_json parse = ordered_json::object();
    for (const auto& [col, type] : d.columns())
      parse[col] = type == CsvDataset::Type::kNumber ? "number" : "string";
    data["datasets"][name] = {{"csv", d.csv()}, {"parse", parse}};
  }

  std::string css, vega, vega_lite, vega_embed, js;
  for (auto [name, out] : {std::pair{"report.css", &css}, {"vega.min.js", &vega},
                           {"vega-lite.min.js", &vega_lite}, {"vega-embed.min.js", &vega_embed},
                           {"report.js", &js}})
    if (Status s = asset(name, out); !s.ok()) return s;

  std::string h;
  h.reserve(vega.size() + vega_lite.size() + vega_embed.size() + 65536);
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<meta name=\"generator\" content=\"gazeflow report\">\n";
  h += "<title>" + escape(page.title) + "</title>\n<style>\n" + css + "</style>\n</head>\n";
  h += "<body>\n<header><h1>" + escape(page.title) + "</h1><p>" + escape(page.subtitle) +
       "</p></header>\n<main>\n";
  for (const Section& s : page.sections) {
    h += "<section id=\"" + escape(s.id) + "\"><h2>" + escape(s.title) + "</h2>\n";
    for (const Block& b : s.blocks)
      h += b.kind == Block::Kind::kHtml
               ? b.content + "\n"
               : "<div class=\"chart\" data-chart=\"" + escape(b.content) + "\"></div>\n";
    h += "</section>\n";
  }
  h += "</main>\n<footer>written by gazeflow report; charts drawn by " + library_versions() +
       " (BSD-3-Clause, inlined below)</footer>\n";
  h += "<script type=\"application/json\" id=\"report-data\">" + script_json(data) + "</script>\n";
  h += "<script>\n" + vega + "\n</script>\n<script>\n" + vega_lite + "\n</script>\n";
  h += "<script>\n" + vega_embed + "\n</script>\n<script>\n" + js + "</script>\n";
  h += "</body>\n</html>\n";
  *html = std::move(h);
  return Status::Ok();
}

}  // namespace gazeflow::report
