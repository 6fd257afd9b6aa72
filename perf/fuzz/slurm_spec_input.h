// The slurm_script fuzz target's input encoding (a SlurmJobSpec from bytes) and its model of
// the shell words of the script's exec line. Header-only, so that tests/host/run/slurm_test.cc
// replays the committed corpus through the same decoding and `bash -n` (docs/fuzzing.md).
#pragma once
#include <cctype>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "host/run/slurm_job.h"

namespace gazeflow::fuzz::slurm_input {

constexpr char kSeparator = '\0';
constexpr char kBatchArgTag = 'a';  // a field starting with it is a run option, else a session
constexpr int kMaxSessionsPerTask = 8;
constexpr int kMaxCpus = 64;

// Fields separated by NUL: ROOT, partition, time, two count bytes (sessions per task, CPUs),
// the gazeflow binary, then sessions (and, tagged 'a', run options) in order.
inline SlurmJobSpec decode(const uint8_t* data, size_t size) {
  std::vector<std::string> f;
  std::string cur;
  for (size_t i = 0; i < size; ++i) {
    if (static_cast<char>(data[i]) == kSeparator) {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += static_cast<char>(data[i]);
    }
  }
  f.push_back(cur);
  SlurmJobSpec spec;
  auto field = [&](size_t i) { return i < f.size() ? f[i] : std::string(); };
  spec.root = field(0);
  spec.partition = field(1);
  spec.time_limit = field(2);
  const std::string counts = field(3);
  if (!counts.empty()) spec.sessions_per_task = 1 + static_cast<uint8_t>(counts[0]) % kMaxSessionsPerTask;
  if (counts.size() > 1) spec.cpus_per_task = 1 + static_cast<uint8_t>(counts[1]) % kMaxCpus;
  spec.gazeflow = field(4);
  for (size_t i = 5; i < f.size(); ++i) {
    if (!f[i].empty() && f[i][0] == kBatchArgTag) spec.batch_args.push_back(f[i].substr(1));
    else spec.sessions.push_back(f[i]);
  }
  return spec;
}

// The words bash makes of one command line in the subset the script writer uses: words split at
// spaces; '...' literal; \X outside quotes is X; "..." with \ before $ ` " \ and $NAME or
// ${NAME:-DEFAULT} from `env`. Anything else the shell would act on (an unquoted $ ` ; | & < >
// ( ), a tab or newline, or an unterminated quote) makes it return false: a value escaped
// its quotes.
inline bool shell_words(std::string_view line, const std::map<std::string, std::string>& env,
                        std::vector<std::string>* words) {
  auto expand = [&](size_t* i, std::string* w) {  // at '$'
    size_t j = *i + 1;
    std::string name, fallback;
    bool braces = j < line.size() && line[j] == '{', has_default = false;
    if (braces) ++j;
    while (j < line.size() && (std::isalnum(static_cast<unsigned char>(line[j])) || line[j] == '_'))
      name += line[j++];
    if (name.empty()) return false;
    if (braces) {
      if (line.substr(j, 2) == ":-") {
        has_default = true;
        j += 2;
        while (j < line.size() && line[j] != '}') fallback += line[j++];
      }
      if (j >= line.size() || line[j] != '}') return false;
      ++j;
    }
    const auto it = env.find(name);
    *w += it != env.end() ? it->second : has_default ? fallback : std::string();
    *i = j - 1;
    return true;
  };
  std::string w;
  bool in_word = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == ' ') {
      if (in_word) words->push_back(w);
      w.clear();
      in_word = false;
      continue;
    }
    in_word = true;
    if (c == '\'') {
      const size_t e = line.find('\'', i + 1);
      if (e == std::string_view::npos) return false;
      w += line.substr(i + 1, e - i - 1);
      i = e;
    } else if (c == '"') {
      for (++i;; ++i) {
        if (i >= line.size()) return false;
        if (line[i] == '"') break;
        if (line[i] == '`') return false;
        if (line[i] == '\\' && i + 1 < line.size() && std::string_view("$`\"\\").find(line[i + 1]) != std::string_view::npos) {
          w += line[++i];
        } else if (line[i] == '$') {
          if (!expand(&i, &w)) return false;
        } else {
          w += line[i];
        }
      }
    } else if (c == '\\') {
      if (i + 1 >= line.size() || line[i + 1] == '\n') return false;  // no line continuations
      w += line[++i];
    } else if (std::string_view("$`;|&<>()\t\n").find(c) != std::string_view::npos) {
      return false;
    } else {
      w += c;
    }
  }
  if (in_word) words->push_back(w);
  return true;
}

}  // namespace gazeflow::fuzz::slurm_input
