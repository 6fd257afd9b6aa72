// The subcommands' view of their command line, parsed by CLI11 (args.cc): --key value,
// --key=value, -k value, --flag and positionals; unknown options are errors naming the option.
#pragma once
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace gazeflow::cli {

class Args {
 public:
  // `options` take a value, `flags` do not. "-h"/"--help" is always a flag.
  Args(std::set<std::string> options, std::set<std::string> flags);

  // Parses argv[1..argc); false with error() set on an unknown or incomplete option.
  bool parse(int argc, char** argv);
  const std::string& error() const { return error_; }

  bool help() const { return has("help"); }
  bool has(const std::string& key) const;
  std::optional<std::string> get(const std::string& key) const;
  std::string get_or(const std::string& key, const std::string& fallback) const;
  // Numeric options: false with error() set when the value does not parse.
  bool get_int(const std::string& key, int* out);
  bool get_double(const std::string& key, double* out);
  // Every value of a repeatable option.
  std::vector<std::string> all(const std::string& key) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::set<std::string> options_, flags_;
  std::multimap<std::string, std::string> values_;
  std::vector<std::string> positional_;
  std::string error_;
};

}  // namespace gazeflow::cli
