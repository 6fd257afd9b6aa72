// The gazeflow executable: dispatches to the subcommands registered under host/cli/.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

#include "host/cli/command.h"

namespace gazeflow::cli {
std::vector<Command>& commands() {
  static std::vector<Command> all;
  return all;
}
}  // namespace gazeflow::cli

namespace {

void usage(FILE* out) {
  auto cmds = gazeflow::cli::commands();
  std::sort(cmds.begin(), cmds.end(),
            [](const auto& a, const auto& b) { return std::strcmp(a.name, b.name) < 0; });
  std::fprintf(out,
               "gazeflow - driver head pose, gaze and distraction from a stereo camera\n\n"
               "usage: gazeflow <command> [options]   (gazeflow <command> --help for more)\n\n"
               "commands:\n");
  for (const auto& c : cmds) std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "-h" || name == "--help" || name == "help") {
    usage(stdout);
    return 0;
  }
  if (name == "--version") {
    std::printf("gazeflow 0.1.0\n");
    return 0;
  }
  for (const auto& c : gazeflow::cli::commands())
    if (name == c.name) return c.run(argc - 1, argv + 1);
  std::fprintf(stderr, "gazeflow: unknown command '%s' (see gazeflow --help)\n", name.c_str());
  return 2;
}
