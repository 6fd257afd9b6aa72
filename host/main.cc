// The gazeflow executable: dispatches to the subcommands registered under host/cli/.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>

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
  std::fprintf(out,
               "\nevery command also takes --verbose: OpenCV's own log lines on stderr (silent\n"
               "otherwise, so that an error is one line of gazeflow's)\n");
}

}  // namespace

int main(int argc, char** argv) {
  // --verbose (anywhere) lets OpenCV log; it is taken out before the command parses argv.
  bool verbose = false;
  int kept = 0;
  for (int i = 0; i < argc; ++i) {
    if (i > 0 && std::strcmp(argv[i], "--verbose") == 0) {
      verbose = true;
      continue;
    }
    argv[kept++] = argv[i];
  }
  argc = kept;
  argv[argc] = nullptr;
  if (!verbose) cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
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
  for (const auto& c : gazeflow::cli::commands()) {
    if (name != c.name) continue;
    // Errors travel as Status values; an exception from a library that escapes anyway is
    // still one line and exit 1, never an abort with a backtrace.
    try {
      return c.run(argc - 1, argv + 1);
    } catch (const cv::Exception& e) {
      std::fprintf(stderr, "gazeflow %s: OpenCV error: %s\n", c.name, e.err.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "gazeflow %s: %s\n", c.name, e.what());
    }
    return 1;
  }
  std::fprintf(stderr, "gazeflow: unknown command '%s' (see gazeflow --help)\n", name.c_str());
  return 2;
}
