// Strict option parsing for gazeflow subcommands.
#include "host/cli/args.h"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>

namespace gazeflow::cli {

Args::Args(std::set<std::string> options, std::set<std::string> flags)
    : options_(std::move(options)), flags_(std::move(flags)) {
  flags_.insert("help");
}

bool Args::parse(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-h") a = "--help";
    if (a.size() > 2 && a.rfind("--", 0) == 0) {
      std::string key = a.substr(2), value;
      bool inline_value = false;
      if (auto eq = key.find('='); eq != std::string::npos) {
        value = key.substr(eq + 1);
        key = key.substr(0, eq);
        inline_value = true;
      }
      if (flags_.count(key)) {
        if (inline_value) { error_ = "option --" + key + " takes no value"; return false; }
        values_.emplace(key, "1");
      } else if (options_.count(key)) {
        if (!inline_value) {
          if (i + 1 >= argc) { error_ = "option --" + key + " needs a value"; return false; }
          value = argv[++i];
        }
        values_.emplace(key, value);
      } else {
        error_ = "unknown option " + a.substr(0, a.find('='));
        return false;
      }
    } else if (a.size() == 2 && a[0] == '-' && a[1] != '-' && options_.count(std::string(1, a[1]))) {
      if (i + 1 >= argc) { error_ = "option " + a + " needs a value"; return false; }
      values_.emplace(std::string(1, a[1]), argv[++i]);
    } else if (a.size() > 1 && a[0] == '-') {
      error_ = "unknown option " + a;
      return false;
    } else {
      positional_.push_back(a);
    }
  }
  return true;
}

bool Args::has(const std::string& key) const { return values_.count(key) > 0; }

std::optional<std::string> Args::get(const std::string& key) const {
  auto it = values_.upper_bound(key);
  if (it == values_.begin()) return std::nullopt;
  --it;  // the last value given wins
  if (it->first != key) return std::nullopt;
  return it->second;
}

std::string Args::get_or(const std::string& key, const std::string& fallback) const {
  auto v = get(key);
  return v ? *v : fallback;
}

bool Args::get_int(const std::string& key, int* out) {
  auto v = get(key);
  if (!v) return true;
  char* end = nullptr;
  errno = 0;
  long x = std::strtol(v->c_str(), &end, 10);
  if (v->empty() || *end) { error_ = "--" + key + ": not an integer: '" + *v + "'"; return false; }
  if (errno == ERANGE || x < INT_MIN || x > INT_MAX) {
    error_ = "--" + key + ": out of range: '" + *v + "'";
    return false;
  }
  *out = static_cast<int>(x);
  return true;
}

bool Args::get_double(const std::string& key, double* out) {
  auto v = get(key);
  if (!v) return true;
  char* end = nullptr;
  double x = std::strtod(v->c_str(), &end);
  if (v->empty() || *end) { error_ = "--" + key + ": not a number: '" + *v + "'"; return false; }
  if (!std::isfinite(x)) { error_ = "--" + key + ": not a finite number: '" + *v + "'"; return false; }
  *out = x;
  return true;
}

std::vector<std::string> Args::all(const std::string& key) const {
  std::vector<std::string> out;
  auto [b, e] = values_.equal_range(key);
  for (auto it = b; it != e; ++it) out.push_back(it->second);
  return out;
}

}  // namespace gazeflow::cli
