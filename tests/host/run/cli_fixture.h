// A short simulated session (45 frames of `driving`, rendered once per gazeflow binary and
// cached in /tmp) and helpers to run the gazeflow binary on it, for the CLI tests.
#pragma once
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <functional>
#include <map>

#include "host/io/json.h"
#include "host/sim/simulator.h"

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

constexpr int kFrames = 45;  // the shortest simulated session: 1.5 s at 30 fps

struct Result {
  int code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

class CliFixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("gazeflow_run_cmd_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    session_ = rendered_session();
    ASSERT_FALSE(session_.empty());
  }

  // ctest runs each test in its own process: the rendered session is cached in /tmp for the
  // current gazeflow binary (which contains the simulator), rendered once and published
  // with an atomic rename so that concurrent test processes never see half a session.
  // A rebuilt binary removes the caches of its older builds.
  static std::string rendered_session() {
    const fs::path tmp = fs::temp_directory_path();
    // Per checkout (the binary's path) as well: two checkouts testing at once must not
    // remove each other's caches as "older binaries".
    const std::string name = "drive" + std::to_string(kFrames) + "_" + std::to_string(::getuid()) + "_" +
                             std::to_string(std::hash<std::string>{}(GAZEFLOW_BINARY) % 1000000007u);
    const std::string prefix = "gazeflow_test_cache_" + name + "_";
    const std::string stamp =
        std::to_string(fs::last_write_time(GAZEFLOW_BINARY).time_since_epoch().count());
    const fs::path cache = tmp / (prefix + stamp);
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(tmp, ec))  // caches of older binaries
      if (e.path().filename().string().rfind(prefix, 0) == 0 && e.path() != cache)
        fs::remove_all(e.path(), ec);
    if (!fs::exists(cache / "drive" / "truth.csv")) {
      const fs::path part = tmp / ("gazeflow_test_part_" + name + "_" + std::to_string(::getpid()));
      SimOptions o;
      o.scenario = "driving";
      o.seconds = (kFrames + 0.5) / o.fps;
      o.seed = 5;
      const Status s = render_session(o, (part / "drive").string());
      EXPECT_TRUE(s.ok()) << s.message();
      if (!s.ok()) return "";
      fs::rename(part, cache, ec);  // fails when another process published first: fine
      fs::remove_all(part, ec);
    }
    return (cache / "drive").string();
  }

  static void TearDownTestSuite() { fs::remove_all(root_); }

  static Result gazeflow(const std::string& args) { return gazeflow_in("", args); }

  // `gazeflow args` run from the folder `cwd` ("" = the test's own), so that a command's
  // relative paths, and any stray relative write, are there.
  static Result gazeflow_in(const fs::path& cwd, const std::string& args) {
    static int n = 0;
    const fs::path out = root_ / ("stdout" + std::to_string(n)), err = root_ / ("stderr" + std::to_string(n));
    ++n;
    const std::string cd = cwd.empty() ? "" : "cd '" + cwd.string() + "' && ";
    const std::string cmd = cd + std::string(GAZEFLOW_BINARY) + " " + args + " >" + out.string() +
                            " 2>" + err.string() + " </dev/null";
    const int status = std::system(cmd.c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  // A session of the first `frames` rendered frames (left has `left_frames`; -1 = same).
  static std::string partial_session(const std::string& name, int frames, int left_frames = -1,
                                     bool with_rig = true) {
    const fs::path d = root_ / name;
    fs::create_directories(d / "right");
    fs::create_directories(d / "left");
    if (with_rig) fs::copy_file(fs::path(session_) / "rig.yml", d / "rig.yml");
    for (int i = 0; i < frames; ++i) {
      char file[32];
      std::snprintf(file, sizeof file, "%06d.png", i);
      fs::copy_file(fs::path(session_) / "right" / file, d / "right" / file);
      if (left_frames < 0 || i < left_frames)
        fs::copy_file(fs::path(session_) / "left" / file, d / "left" / file);
    }
    return d.string();
  }

  static json::Value summary(const fs::path& out) {
    json::Value v;
    const Status s = json::parse_file((out / "summary.json").string(), &v);
    EXPECT_TRUE(s.ok()) << s.message();
    return v;
  }

  // Starts `gazeflow args` without waiting (stdout/stderr to files under root_).
  static pid_t spawn(const std::string& args, const std::string& log_name) {
    const std::string cmd = "exec " + std::string(GAZEFLOW_BINARY) + " " + args + " >" +
                            (root_ / (log_name + ".out")).string() + " 2>" +
                            (root_ / (log_name + ".err")).string() + " </dev/null";
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    return pid;
  }

  // Exit code of a spawned process (-signal when a signal ended it).
  static int wait_exit(pid_t pid) {
    if (auto it = exited_.find(pid); it != exited_.end()) return it->second;
    int status = 0;
    if (::waitpid(pid, &status, 0) != pid) return -1000;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  }

  // Waits until `done()` or until `pid` has exited; true in the first case.
  static bool wait_until(const std::function<bool()>& done, pid_t pid) {
    for (int i = 0; i < 6000; ++i) {
      if (done()) return true;
      int status = 0;
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        exited_[pid] = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  // Waits until `path` has at least `lines` newline-terminated lines (and fewer than
  // `below`) or `pid` has exited; true in the first case.
  static bool wait_for_lines(const fs::path& path, int lines, pid_t pid, int below = 1 << 30) {
    return wait_until([&] {
      const int n = count_lines(slurp(path));
      return n >= lines && n < below;
    }, pid);
  }

  static inline fs::path root_;
  static inline std::string session_;
  static inline std::map<pid_t, int> exited_;
};

}  // namespace
}  // namespace gazeflow
