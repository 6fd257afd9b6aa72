// Strict option parsing for gazeflow subcommands, on CLI11.
#include "host/cli/args.h"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>

#include <CLI/CLI.hpp>

namespace gazeflow::cli {

Args::Args(std::set<std::string> options, std::set<std::string> flags)
    : options_(std::move(options)), flags_(std::move(flags)) {
  flags_.insert("help");
}

// CLI11 does the parsing. Each command's options are declared to it as repeatable
// single-value options (the last value wins in get(), all() keeps every one), so the commands
// keep their flags, their own usage texts and their exit codes; only the wording of a few
// parse errors is mapped back onto ours.
bool Args::parse(int argc, char** argv) {
  CLI::App app;
  app.set_help_flag();  // -h/--help is one of our flags: the commands print their own usage
  app.allow_windows_style_options(false);
  app.positionals_at_end(false);
  std::map<std::string, std::vector<std::string>> values;
  std::map<std::string, int64_t> counts;
  auto name_of = [](const std::string& k) { return k.size() == 1 ? "-" + k : "--" + k; };
  for (const auto& k : options_)
    app.add_option(name_of(k), values[k])
        ->type_size(1)
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->allow_extra_args(false);
  for (const auto& k : flags_) {
    const std::string names = k == "help" ? "-h,--help" : name_of(k);
    app.add_flag(names, counts[k])->disable_flag_override();
  }
  app.add_option("positional", positional_)->allow_extra_args(true);
  // "-o=DIR" is no short option form of ours (CLI11 would take "=DIR" as the value).
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.size() > 2 && a[0] == '-' && a[1] != '-' && a[2] == '=') {
      error_ = "unknown option " + a.substr(0, 2) + "= (use " + a.substr(0, 2) + " VALUE)";
      return false;
    }
    if (const size_t eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos &&
                                       flags_.count(a.substr(2, eq - 2))) {
      error_ = "option " + a.substr(0, eq) + " takes no value";
      return false;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ExtrasError& e) {
    std::string extra = e.what();
    const size_t dash = extra.find('-');
    const std::string arg = dash == std::string::npos ? extra : extra.substr(dash);
    error_ = "unknown option " + arg.substr(0, arg.find_first_of(" =]"));
    return false;
  } catch (const CLI::ArgumentMismatch& e) {
    const std::string what = e.what();  // "-o: 1 required TEXT missing"
    error_ = "option " + what.substr(0, what.find(':')) + " needs a value";
    return false;
  } catch (const CLI::ParseError& e) {
    error_ = e.what();
    return false;
  }
  for (const auto& [k, vs] : values)
    for (const auto& v : vs) values_.emplace(k, v);
  for (const auto& [k, n] : counts)
    if (n > 0) values_.emplace(k, "1");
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
