// The fuzzers' corpora and every crash they found, as regression tests in the normal build
// (docs/fuzzing.md "Regression test"): each file of perf/fuzz/corpus/<target>/ and
// perf/fuzz/regressions/<target>/ goes through the same target body as in the fuzzer
// (perf/fuzz/targets_impl.h), which must return a Status, ok or error, without breaking one of
// the parser's promises. Each input runs in a child process with a time limit, so that a
// crash or a hang fails the test naming the file instead of taking the test binary down.
#include "perf/fuzz/targets_impl.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace gazeflow {
namespace fuzz {
void PrintTo(const Target& t, std::ostream* os) { *os << t.name; }
}  // namespace fuzz
namespace {

namespace fs = std::filesystem;

const fs::path kFuzzDir = fs::path(GAZEFLOW_SOURCE_DIR) / "perf" / "fuzz";
constexpr unsigned kSecondsPerInput = 5;

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file()) out.push_back(it->path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Runs the target on `bytes` in a child process: "" when it returned a Status and kept its
// promises, otherwise what went wrong.
std::string run_isolated(const fuzz::Target& target, const std::string& bytes) {
  int fds[2];
  if (::pipe(fds) != 0) return "pipe() failed";
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return "fork() failed";
  if (pid == 0) {
    ::close(fds[0]);
    ::alarm(kSecondsPerInput);
    const fuzz::Outcome o =
        target.run(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    const std::string report = o.violation;
    for (size_t off = 0; off < report.size();) {
      const ssize_t n = ::write(fds[1], report.data() + off, report.size() - off);
      if (n <= 0) break;
      off += static_cast<size_t>(n);
    }
    std::error_code ec;
    fs::remove_all(fuzz::detail::scratch_dir(), ec);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string report;
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) report.append(buf, static_cast<size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status))
    return WTERMSIG(status) == SIGALRM
               ? "no result after " + std::to_string(kSecondsPerInput) + " s (a hang)"
               : "crashed with signal " + std::to_string(WTERMSIG(status)) +
                     (report.empty() ? "" : ": " + report);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return "exited with status " + std::to_string(WEXITSTATUS(status));
  return report;
}

class FuzzCorpus : public testing::TestWithParam<fuzz::Target> {};

TEST_P(FuzzCorpus, EveryCorpusAndRegressionFileIsHandled) {
  const fuzz::Target& t = GetParam();
  const std::vector<fs::path> corpus = files_in(kFuzzDir / "corpus" / t.name);
  EXPECT_FALSE(corpus.empty()) << "no seeds in perf/fuzz/corpus/" << t.name;
  std::vector<fs::path> inputs = corpus;
  for (const fs::path& p : files_in(kFuzzDir / "regressions" / t.name)) inputs.push_back(p);
  for (const fs::path& p : inputs) {
    SCOPED_TRACE(p.string());
    EXPECT_EQ(run_isolated(t, read_bytes(p)), "");
  }
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzCorpus, testing::ValuesIn(fuzz::kTargets),
                         [](const testing::TestParamInfo<fuzz::Target>& i) {
                           return std::string(i.param.name);
                         });

// Every fuzzer (perf/fuzz/<name>_fuzz.cc) is one of kTargets, so its corpus is tested here, and
// every corpus or regression folder belongs to a target.
TEST(FuzzCorpus, EveryFuzzerIsCovered) {
  std::set<std::string> names, fuzzers, folders;
  for (const fuzz::Target& t : fuzz::kTargets) names.insert(t.name);
  for (const fs::path& p : files_in(kFuzzDir)) {
    const std::string f = p.filename().string();
    if (f.size() > 8 && f.compare(f.size() - 8, 8, "_fuzz.cc") == 0)
      fuzzers.insert(f.substr(0, f.size() - 8));
  }
  EXPECT_EQ(fuzzers, names);
  for (const char* sub : {"corpus", "regressions"})
    for (const auto& e : fs::directory_iterator(kFuzzDir / sub))
      EXPECT_TRUE(names.count(e.path().filename().string())) << e.path();
}

}  // namespace
}  // namespace gazeflow
