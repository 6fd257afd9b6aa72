// A real Eclipse Mosquitto broker for tests: its own config, password file, optional ACL file
// and persistence in a temporary folder, listening on a free loopback port only; started,
// stopped (SIGTERM, so that it saves its sessions) and restarted on the same port.
#pragma once
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "base/status.h"

namespace gazeflow::testing {

inline constexpr const char* kMosquitto = "/usr/sbin/mosquitto";
inline constexpr const char* kMosquittoPasswd = "/usr/bin/mosquitto_passwd";

// A loopback port nobody listens on now.
inline int free_loopback_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof(a);
  int port = -1;
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0 &&
      getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  close(fd);
  return port;
}

inline bool port_accepts(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<uint16_t>(port));
  const bool ok = connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0;
  close(fd);
  return ok;
}

class MosquittoBroker {
 public:
  // These users (name, password); anonymous clients are refused. With `acl_file`, the
  // broker enforces it (docs/examples/mosquitto.acl).
  // With `websockets`, also an MQTT-over-WebSockets listener (ws_port()) for the web page.
  MosquittoBroker(std::vector<std::pair<std::string, std::string>> users, std::string acl_file = "",
                  bool websockets = false)
      : users_(std::move(users)), acl_file_(std::move(acl_file)) {
    dir_ = std::filesystem::temp_directory_path() /
           ("gazeflow-broker-" + std::to_string(getpid()) + "-" + std::to_string(counter()++));
    std::filesystem::create_directories(dir_);
    port_ = free_loopback_port();
    while (websockets && (ws_port_ < 0 || ws_port_ == port_)) ws_port_ = free_loopback_port();
  }
  MosquittoBroker(const MosquittoBroker&) = delete;
  MosquittoBroker& operator=(const MosquittoBroker&) = delete;
  ~MosquittoBroker() {
    stop();
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  int port() const { return port_; }
  int ws_port() const { return ws_port_; }
  std::string dir() const { return dir_.string(); }

  Status start() {
    if (pid_ > 0) return Status::Ok();
    if (access(kMosquitto, X_OK) != 0 || access(kMosquittoPasswd, X_OK) != 0)
      return Status::Error(std::string(kMosquitto) + " or mosquitto_passwd missing (scripts/setup installs mosquitto)");
    const std::string passwd = (dir_ / "passwd").string(), conf = (dir_ / "mosquitto.conf").string();
    if (!std::filesystem::exists(passwd)) {
      for (size_t i = 0; i < users_.size(); ++i) {
        const std::string cmd = std::string(kMosquittoPasswd) + (i == 0 ? " -c" : "") + " -b '" + passwd +
                                "' '" + users_[i].first + "' '" + users_[i].second + "' >/dev/null 2>&1";
        if (std::system(cmd.c_str()) != 0) return Status::Error("mosquitto_passwd failed");
      }
    }
    std::ofstream c(conf);
    c << "listener " << port_ << " 127.0.0.1\n"
      << "allow_anonymous false\n"
      << "password_file " << passwd << "\n"
      << (acl_file_.empty() ? "" : "acl_file " + acl_file_ + "\n")
      // Mosquitto 2.0.11's WebSocket listener ignores an IP address but honours an interface
      // name: "lo" keeps it on 127.0.0.1 (docs/live.md).
      << (ws_port_ > 0 ? "listener " + std::to_string(ws_port_) + " lo\nprotocol websockets\n" : "")
      << "persistence true\n"
      << "persistence_location " << dir_.string() << "/\n"
      << "log_dest file " << (dir_ / "mosquitto.log").string() << "\n"
      // As root, mosquitto would switch to the `mosquitto` user, which cannot read our files.
      << "user " << (getuid() == 0 ? "root" : "mosquitto") << "\n";
    c.close();
    const char* argv[] = {kMosquitto, "-c", conf.c_str(), nullptr};
    if (posix_spawn(&pid_, kMosquitto, nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) {
      pid_ = -1;
      return Status::Error("cannot start mosquitto");
    }
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!port_accepts(port_)) {
      int st = 0;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = -1;
        return Status::Error("mosquitto exited at start; see " + (dir_ / "mosquitto.log").string());
      }
      if (std::chrono::steady_clock::now() > until) return Status::Error("mosquitto did not listen within 10 s");
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return Status::Ok();
  }
  void stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    int st = 0;
    waitpid(pid_, &st, 0);
    pid_ = -1;
  }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  std::vector<std::pair<std::string, std::string>> users_;
  std::string acl_file_;
  std::filesystem::path dir_;
  int port_ = -1, ws_port_ = -1;
  pid_t pid_ = -1;
};

}  // namespace gazeflow::testing
