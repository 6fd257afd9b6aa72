// The bodies of the manifest and slurm_script fuzz targets (targets.h), included at the end of
// targets_impl.h: session lists read back as written, and job scripts in which no value of the
// spec can become a line or a word of its own (docs/fuzzing.md, docs/scaling.md).
#pragma once
#include "host/io/quote.h"
#include "host/run/batch_share.h"
#include "host/run/manifest.h"
#include "host/run/slurm_job.h"
#include "perf/fuzz/slurm_spec_input.h"

namespace gazeflow::fuzz {
namespace detail {

constexpr const char* kManifestName = "manifest.txt";

// A model of glob(3) for user manifests, so that fuzzed patterns never walk the real file
// system: by the pattern's length, a read error, no match, or two sorted matches.
inline bool model_glob(const std::string& pattern, std::vector<std::string>* matches) {
  switch (pattern.size() % 3) {
    case 0: return false;
    case 1: return true;
    default:
      matches->push_back(pattern + "/a");
      matches->push_back(pattern + "/b");
      return true;
  }
}

inline std::string one_line_error(const Status& s, const std::string& name) {
  if (s.ok()) return "";
  if (s.message().find('\n') != std::string::npos) return "an error of more than one line: " + s.message();
  return check_error_names(s, name);
}

// Writes `sessions` as a resolved list and reads it back: "" when it gives back exactly them.
inline std::string list_round_trip(const std::vector<std::string>& sessions) {
  std::string text;
  if (Status s = resolved_list(sessions, &text); !s.ok()) return "resolved_list refused: " + s.message();
  size_t newlines = 0;
  for (char c : text) {
    newlines += c == '\n';
    if (c != '\n' && (static_cast<unsigned char>(c) < 0x20 || c == 0x7f))
      return "a raw control byte in a resolved list";
  }
  if (newlines != sessions.size() + 1) return "a resolved list is not one line per session";
  std::vector<std::string> back;
  if (Status s = parse_resolved_list(text, kManifestName, &back); !s.ok())
    return "a written list does not parse: " + s.message();
  if (back != sessions) return "a resolved list reads back other sessions than were written";
  return "";
}

// The script split into the lines bash sees: a newline inside quotes continues the line; a
// line starting with '#' is a comment to its end.
inline std::vector<std::string> script_lines(const std::string& s) {
  std::vector<std::string> lines;
  std::string cur;
  bool comment = false, escaped = false;
  char quote = 0;
  for (char c : s) {
    if (cur.empty() && !quote && c == '#') comment = true;
    if (c == '\n' && !quote && !escaped) {
      lines.push_back(cur);
      cur.clear();
      comment = false;
      continue;
    }
    if (escaped) {
      escaped = false;  // \X outside single quotes: X is no quote (a newline: a continuation)
    } else if (!comment) {
      if (c == '\\' && quote != '\'') escaped = true;
      else if (!quote && (c == '\'' || c == '"')) quote = c;
      else if (quote == c) quote = 0;
    }
    cur += c;
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

// A model of sbatch's tokeniser of #SBATCH lines (src/sbatch/opt.c, _get_argument): the value
// is one argument only when it holds no whitespace or control byte, no quote, backslash or
// '#'; in --output, '%' only in the one pattern we write.
inline bool one_sbatch_argument(const std::string& value, bool output) {
  const std::string_view v = value;
  size_t percents = 0;
  for (char ch : v) {
    const auto c = static_cast<unsigned char>(ch);
    if (c <= 0x20 || c == 0x7f || ch == '"' || ch == '\'' || ch == '\\' || ch == '#') return false;
    percents += ch == '%';
  }
  if (!output) return true;
  const std::string_view tail = "/task-%a.log";
  return percents == 1 && v.size() >= tail.size() && v.substr(v.size() - tail.size()) == tail;
}

// What the script must be (slurm_job.h): the shebang, comments and exactly the expected
// #SBATCH lines, `set -eu`, one exec of the binary with the expected arguments, nothing else.
inline std::string check_script(const SlurmJobSpec& spec, int tasks, const std::string& text) {
  const std::vector<std::string> lines = script_lines(text);
  if (text.empty() || text.back() != '\n') return "the script does not end with a newline";
  const std::string dir = spec.root + "/slurm";
  std::vector<std::string> sbatch = {"--job-name=gazeflow", "--array=0-" + std::to_string(tasks - 1),
                                     "--output=" + dir + "/task-%a.log",
                                     "--cpus-per-task=" + std::to_string(spec.cpus_per_task)};
  if (!spec.partition.empty()) sbatch.push_back("--partition=" + spec.partition);
  if (!spec.time_limit.empty()) sbatch.push_back("--time=" + spec.time_limit);
  size_t i = 0, n_sbatch = 0;
  if (lines.empty() || lines[i++] != "#!/bin/bash") return "no #!/bin/bash first";
  for (; i < lines.size() && !lines[i].empty() && lines[i][0] == '#'; ++i) {
    const std::string& l = lines[i];
    for (char c : l)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return "a control byte in a comment line";
    if (l.rfind("#SBATCH", 0) != 0) continue;
    if (n_sbatch >= sbatch.size() || l != "#SBATCH " + sbatch[n_sbatch])
      return "an unexpected #SBATCH line: " + quote::c_escape(l);
    if (!one_sbatch_argument(l.substr(l.find('=') + 1), l.rfind("#SBATCH --output=", 0) == 0))
      return "an #SBATCH value that sbatch would split or cut: " + quote::c_escape(l);
    ++n_sbatch;
  }
  if (n_sbatch != sbatch.size()) return "missing #SBATCH lines";
  if (i >= lines.size() || lines[i++] != "set -eu") return "no `set -eu` after the directives";
  if (i + 1 != lines.size() || lines[i].rfind("exec ", 0) != 0)
    return "not one exec line at the end: " + quote::c_escape(i < lines.size() ? lines[i] : "");
  constexpr const char* kTask = "7";
  std::vector<std::string> words;
  if (!slurm_input::shell_words(lines[i], {{"SLURM_ARRAY_TASK_ID", kTask}}, &words))
    return "a value escaped its quotes in the exec line: " + quote::c_escape(lines[i]);
  std::vector<std::string> expected = {"exec", spec.gazeflow, "batch", "--manifest",
                                       dir + "/manifest.txt", "--share",
                                       std::string(kTask) + "/" + std::to_string(tasks), "-o",
                                       spec.root, "--batch-json",
                                       dir + "/batch-" + kTask + ".json", "-j",
                                       std::to_string(spec.cpus_per_task)};
  expected.insert(expected.end(), spec.batch_args.begin(), spec.batch_args.end());
  if (words != expected) return "the exec line's words are not the spec's: " + quote::c_escape(lines[i]);
  return "";
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------
// Session manifests: user manifests (a glob model) and resolved lists (literal).

Outcome manifest(const uint8_t* data, size_t size) {
  return detail::guarded([&]() -> Outcome {
    const std::string text = detail::as_string(data, size);
    const bool resolved = text.rfind(std::string(kResolvedListHeader) + "\n", 0) == 0;
    std::vector<std::string> sessions;
    Outcome o;
    o.status = resolved ? parse_resolved_list(text, detail::kManifestName, &sessions)
                        : parse_user_manifest(text, detail::kManifestName, detail::model_glob, &sessions);
    if (std::string v = detail::one_line_error(o.status, detail::kManifestName); !v.empty()) {
      o.violation = v;
      return o;
    }
    for (const std::string& s : sessions)
      if (s.empty() || s.find('\0') != std::string::npos)
        return {o.status, "an accepted session is empty or holds a NUL byte"};
    if (resolved && o.status.ok()) {
      // Literal: the same list through write and read, and through the file reader.
      if (std::string v = detail::list_round_trip(sessions); !v.empty()) return {o.status, v};
      const std::string& path = detail::input_file(data, size);
      std::vector<std::string> from_file;
      const Status f = read_manifest(path, &from_file);
      if (!f.ok() || from_file != sessions)
        return {o.status, "read_manifest reads the file otherwise than the text: " + f.message()};
    }
    // Whatever the bytes, as NUL-separated names under '/': written then read, the same list.
    std::vector<std::string> names(1, "/");
    for (char c : text) {
      if (c == '\0') names.push_back("/");
      else names.back() += c;
    }
    if (std::string v = detail::list_round_trip(names); !v.empty()) return {o.status, v};
    return o;
  });
}

// ---------------------------------------------------------------------------------------------
// The job script of `gazeflow slurm` on a spec decoded from the bytes (slurm_spec_input.h).

Outcome slurm_script(const uint8_t* data, size_t size) {
  return detail::guarded([&]() -> Outcome {
    SlurmJobSpec spec = slurm_input::decode(data, size);
    Outcome o;
    o.status = check_slurm_spec(spec);
    const int tasks = parts_for(spec.sessions.size(), spec.sessions_per_task);
    std::string text;
    const Status written = gazeflow::slurm_script(spec, tasks, &text);
    if (written.ok() != o.status.ok()) return {o.status, "slurm_script and check_slurm_spec disagree"};
    if (!o.status.ok()) {
      if (o.status.message().find('\n') != std::string::npos)
        return {o.status, "an error of more than one line: " + o.status.message()};
      return o;
    }
    if (std::string v = detail::check_script(spec, tasks, text); !v.empty()) return {o.status, v};
    if (std::string v = detail::list_round_trip(spec.sessions); !v.empty()) return {o.status, v};
    // The files themselves, under a ROOT of our own (a fuzzed ROOT is never created).
    spec.root = (detail::scratch_dir() / "job").string();
    std::string script;
    int n = 0;
    if (Status s = write_slurm_job(spec, &script, &n); !s.ok())
      return {o.status, "write_slurm_job failed on a checked spec: " + s.message()};
    std::vector<std::string> back;
    if (Status s = read_manifest(spec.root + "/slurm/manifest.txt", &back); !s.ok() || back != spec.sessions)
      return {o.status, "the written manifest reads back other sessions: " + s.message()};
    return o;
  });
}

}  // namespace gazeflow::fuzz
