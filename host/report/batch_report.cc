// Shaping a batch's sessions into the overview page.
#include "host/report/batch_report.h"

#include <cmath>
#include <map>

#include "engine/analytics/event.h"
#include "host/io/quote.h"
#include "host/report/charts.h"

namespace gazeflow::report {
namespace {

using Type = CsvDataset::Type;

double number(const json::Value* v) { return v && v->is_number() ? v->number : std::nan(""); }
const json::Value* at(const json::Value* v, const char* key) { return v ? v->find(key) : nullptr; }

}  // namespace

Page batch_page(const std::string& root, const std::vector<BatchSession>& sessions) {
  Page p;
  p.title = "gazeflow batch report: " + root;
  std::map<std::string, int> by_status;
  for (const BatchSession& s : sessions) ++by_status[s.entry.status];
  p.subtitle = std::to_string(sessions.size()) + " sessions";
  for (const auto& [status, count] : by_status) p.subtitle += ", " + std::to_string(count) + " " + status;

  CsvDataset ds({{"name", Type::kString}, {"prc", Type::kNumber}, {"fps", Type::kNumber},
                 {"perclos", Type::kNumber}});
  bool any_perclos = false;
  CsvDataset ev({{"name", Type::kString}, {"kind", Type::kString}, {"count", Type::kNumber}});
  std::string rows;
  for (const BatchSession& s : sessions) {
    const BatchEntry& e = s.entry;
    const json::Value* st = s.have_summary ? s.summary.find("statistics") : nullptr;
    const double pose_pct = e.has_summary && e.frames > 0 ? 100.0 * e.frames_with_pose / e.frames
                                                          : std::nan("");
    const double prc = 100 * number(at(st, "prc"));
    // Fatigue (docs/analytics.md "Fatigue"): the session's P80 and its completed episodes.
    const json::Value* fatigue = at(st, "fatigue");
    const double perclos = 100 * number(at(fatigue, "perclos"));
    any_perclos = any_perclos || std::isfinite(perclos);
    ds.add_row({quote::csv_field(e.name), CsvDataset::num(prc, 2),
                CsvDataset::num(e.has_summary ? e.fps : std::nan(""), 2),
                CsvDataset::num(perclos, 2)});
    auto count = [&](const char* key) { return cell(number(at(fatigue, key)), 0); };
    int64_t events = 0;  // each count is at most INT_MAX (range-checked at load), their sum not
    if (const json::Value* c = at(st, "event_counts"))
      for (const char* k : event_kind::kAll) {
        const double v = number(c->find(k));
        if (!(v > 0)) continue;
        ev.add_row({quote::csv_field(e.name), k, CsvDataset::num(v, 0)});
        events += static_cast<int64_t>(v);
      }
    // The link is a URL: each segment percent-encoded and "./" in front, so that a folder
    // named "javascript:alert(1)" is a relative path and not a scheme (quote::relative_url).
    const std::string name =
        s.link.empty() ? escape(e.name)
                       : "<a href=\"" + quote::html(quote::relative_url(s.link)) + "\">" +
                             escape(e.name) + "</a>";
    auto td = [](const std::string& v) { return "<td class=\"num\">" + escape(v) + "</td>"; };
    rows += "<tr><td>" + name + "</td><td class=\"status-" + escape(e.status) + "\">" +
            escape(e.status) + "</td>" + td(e.has_summary ? std::to_string(e.frames) : "–") +
            td(cell(pose_pct, 1)) + td(cell(e.has_summary ? e.fps : std::nan(""), 1)) +
            td(cell(prc, 1)) + td(cell(number(at(st, "eyes_off_road_s")), 1)) +
            td(cell(number(at(st, "blinks")), 0)) + td(cell(perclos, 1)) + td(count("microsleeps")) +
            td(count("sleeps")) + td(count("nods")) + td(count("unresponsive")) +
            td(st ? std::to_string(events) : "–") + "<td>" + escape(e.error) + "</td></tr>";
  }
  Section t{"sessions", "Sessions", {}};
  t.html("<p class=\"note\">From " + escape(root) +
         "/batch.json; a session's name links to its own report.</p><div class=\"scroll\" "
         "style=\"max-height:none\"><table><thead><tr><th>session</th><th>status</th>"
         "<th>frames</th><th>with a pose (%)</th><th>fps</th><th>PRC (%)</th>"
         "<th>eyes off road (s)</th><th>blinks</th><th>PERCLOS (%)</th><th>microsleeps</th>"
         "<th>sleeps</th><th>nods</th><th>unresponsive</th><th>events</th><th>error</th></tr>"
         "</thead>"
         "<tbody>" + rows + "</tbody></table></div>");
  p.sections.push_back(std::move(t));
  if (ds.rows() > 0) {
    p.datasets["sessions"] = std::move(ds);
    p.charts["batch_prc"] = charts::batch_prc();
    p.charts["batch_speed"] = charts::batch_speed();
    Section c{"prc", "PRC, PERCLOS and speed per session", {}};
    c.chart("batch_prc");
    if (any_perclos) {
      p.charts["batch_perclos"] = charts::batch_perclos();
      c.chart("batch_perclos");
    }
    c.chart("batch_speed");
    p.sections.push_back(std::move(c));
  }
  if (ev.rows() > 0) {
    p.datasets["batch_events"] = std::move(ev);
    p.charts["batch_events"] = charts::batch_events();
    Section c{"events", "Distraction and fatigue events per session", {}};
    c.chart("batch_events");
    p.sections.push_back(std::move(c));
  }
  return p;
}

}  // namespace gazeflow::report
