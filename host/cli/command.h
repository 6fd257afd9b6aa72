// Subcommand registry of the gazeflow executable: each host/cli/<name>.cc registers itself
// with GAZEFLOW_COMMAND, and main() dispatches on argv[1].
#pragma once
#include <string>
#include <vector>

namespace gazeflow::cli {

// run() receives argv with the subcommand name at argv[0]; returns the exit code.
struct Command {
  const char* name;
  const char* summary;
  int (*run)(int argc, char** argv);
};

std::vector<Command>& commands();

struct Registrar {
  explicit Registrar(Command c) { commands().push_back(c); }
};

}  // namespace gazeflow::cli

#define GAZEFLOW_COMMAND(ident, name, summary, fn) \
  static ::gazeflow::cli::Registrar gazeflow_command_##ident({name, summary, fn})
