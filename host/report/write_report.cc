// Report files: inputs -> Page -> HTML, written atomically.
#include "host/report/write_report.h"

#include <chrono>
#include <filesystem>

#include "host/io/atomic_file.h"
#include "host/io/output_files.h"
#include "host/report/batch_report.h"
#include "host/report/report_target.h"
#include "host/report/session_report.h"

namespace gazeflow::report {
namespace {

namespace fs = std::filesystem;

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Status write_page(const Page& page, const std::string& path, size_t* bytes) {
  std::string html;
  if (Status s = render_page(page, &html); !s.ok()) return s;
  if (Status s = write_file_atomic(path, html); !s.ok()) return s;
  *bytes = html.size();
  return Status::Ok();
}

}  // namespace

Status write_session_report(const std::string& out_dir, const SessionInputOptions& options,
                            const std::string& html_path, WriteStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  SessionInputs in;
  if (Status s = load_session_inputs(out_dir, options, &in); !s.ok()) return s;
  *stats = WriteStats{};
  if (Status s = write_page(session_page(in), html_path, &stats->bytes); !s.ok()) return s;
  stats->sessions = 1;
  stats->note = in.eval_note;
  stats->seconds = since(t0);
  return Status::Ok();
}

Status write_batch_report(const std::string& root, const SessionInputOptions& options,
                          const std::string& html_path, WriteStats* stats,
                          const std::function<void(const std::string&)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  *stats = WriteStats{};
  std::vector<BatchEntry> entries;
  if (Status s = read_batch_json(root + "/batch.json", &entries); !s.ok()) return s;
  std::error_code ec;
  const fs::path page_dir = fs::absolute(html_path, ec).parent_path();
  std::vector<BatchSession> sessions;
  for (const BatchEntry& e : entries) {
    BatchSession b;
    b.entry = e;
    // A finished session is in ROOT/NAME whatever path the batch was given (batch.json's
    // "output" is as typed on its command line).
    // Names are output folders of ROOT (host/run/output_names.h): never a path elsewhere.
    if (e.name.empty() || e.name == "." || e.name == ".." || e.name.find('/') != std::string::npos)
      return Status::Error(root + "/batch.json: session name '" + e.name + "' is not a folder of " + root);
    const std::string out = root + "/" + e.name;
    const bool finished = e.status == "done" || e.status == "skipped" || e.status == "no_face";
    std::error_code sec;
    const bool have_summary = finished && fs::exists(out + "/" + output_files::kSummary, sec);
    if (sec) return Status::Error(out + "/" + output_files::kSummary + ": " + sec.message());
    if (have_summary) {
      if (progress) progress(e.name);
      SessionInputOptions o = options;
      o.session.clear();  // each session's own, from its summary.json
      SessionInputs in;
      if (Status s = load_session_inputs(out, o, &in); !s.ok())
        return Status::Error(e.name + ": " + s.message());
      size_t bytes = 0;
      const std::string page = out + "/report.html";
      if (Status s = check_replaceable_report(page); !s.ok()) return s;
      if (Status s = write_page(session_page(in), page, &bytes); !s.ok())
        return Status::Error(e.name + ": " + s.message());
      ++stats->sessions;
      b.have_summary = true;
      b.summary = std::move(in.summary);
      b.link = fs::relative(fs::absolute(page, ec), page_dir, ec).generic_string();
    }
    sessions.push_back(std::move(b));
  }
  if (Status s = write_page(batch_page(root, sessions), html_path, &stats->bytes); !s.ok())
    return s;
  stats->seconds = since(t0);
  return Status::Ok();
}

}  // namespace gazeflow::report
