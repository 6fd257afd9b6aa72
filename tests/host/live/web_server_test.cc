// The instructor page's server under slow clients, on 127.0.0.1: idle and trickling
// connections neither stall a normal request nor stay open past the read timeout, and a
// connection beyond the limit is refused at once rather than queued (docs/live.md).
#include "host/live/web_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace gazeflow {
namespace {

using Clock = std::chrono::steady_clock;

// Far above the milliseconds a page takes, far below the 10-20 s stalls of a server that
// queues connections behind slow ones: the bound on every client wait below.
constexpr int kClientTimeoutMs = 5000;

// A loopback TCP connection, or -1.
int connect_loopback(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<uint16_t>(port));
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// Reads until the peer closes or `deadline`; false on the deadline.
bool read_to_end(int fd, Clock::time_point deadline, std::string* got) {
  char buf[65536];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n == 0) return true;
    if (n < 0) return errno == ECONNRESET;  // closed with a byte of ours unread: closed all the same
    got->append(buf, static_cast<size_t>(n));
  }
}

struct Response {
  bool completed = false;
  std::string text;
  double seconds = 0;
};

// GET `path` with Connection: close, within kClientTimeoutMs.
Response get(int port, const std::string& path) {
  Response r;
  const auto t0 = Clock::now();
  const int fd = connect_loopback(port);
  if (fd < 0) return r;
  const std::string request = "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
  if (::send(fd, request.data(), request.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(request.size()))
    r.completed = read_to_end(fd, t0 + std::chrono::milliseconds(kClientTimeoutMs), &r.text);
  ::close(fd);
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

bool is_ok_page(const Response& r) {
  return r.completed && r.text.rfind("HTTP/1.1 200", 0) == 0 && r.text.find("<html") != std::string::npos;
}

// Sends one byte of a request to each socket every `period` until stopped: clients that
// trickle a request that never ends.
class Trickler {
 public:
  Trickler(std::vector<int> fds, std::chrono::milliseconds period) : fds_(std::move(fds)) {
    thread_ = std::thread([this, period] {
      const std::string request = "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n";
      std::unique_lock<std::mutex> lock(mutex_);
      for (size_t i = 0; !stop_; ++i) {
        for (int fd : fds_) (void)::send(fd, &request[i % request.size()], 1, MSG_NOSIGNAL | MSG_DONTWAIT);
        stopped_.wait_for(lock, period, [&] { return stop_; });  // the pace, not a condition
      }
    });
  }
  ~Trickler() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    stopped_.notify_all();
    thread_.join();
  }

 private:
  std::vector<int> fds_;
  std::mutex mutex_;
  std::condition_variable stopped_;
  bool stop_ = false;
  std::thread thread_;
};

TEST(WebPageServer, IdleAndTricklingClientsNeitherStallThePageNorStayOpen) {
  WebPageOptions o;
  o.port = 0;
  o.read_timeout_s = 2;  // the default is 5 s: shorter, for a shorter test
  std::unique_ptr<WebPageServer> server;
  const Status s = WebPageServer::Start(o, &server);
  ASSERT_TRUE(s.ok()) << s.message();
  const int port = server->port();
  ASSERT_TRUE(is_ok_page(get(port, "/")));  // the server runs

  constexpr int kIdle = 16, kTrickling = 16;
  std::vector<int> idle, trickling;
  for (int i = 0; i < kIdle; ++i) idle.push_back(connect_loopback(port));
  for (int i = 0; i < kTrickling; ++i) trickling.push_back(connect_loopback(port));
  for (int fd : idle) ASSERT_GE(fd, 0);
  for (int fd : trickling) ASSERT_GE(fd, 0);
  const auto opened = Clock::now();
  {
    Trickler trickle(trickling, std::chrono::milliseconds(250));
    // While all 32 hold their connections, the page and its config answer.
    const Response page = get(port, "/");
    EXPECT_TRUE(is_ok_page(page)) << page.text.substr(0, 200);
    const Response config = get(port, "/config.json");
    EXPECT_TRUE(config.completed && config.text.rfind("HTTP/1.1 200", 0) == 0) << config.text;
    std::printf("page with %d idle + %d trickling clients: %.1f ms, config.json %.1f ms\n", kIdle, kTrickling,
                page.seconds * 1e3, config.seconds * 1e3);

    // The server closes each slow connection once its read timeout has passed.
    const auto deadline = opened + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(o.read_timeout_s)) +
                          std::chrono::milliseconds(kClientTimeoutMs);
    for (int fd : idle) {
      std::string junk;
      EXPECT_TRUE(read_to_end(fd, deadline, &junk)) << "an idle connection is still open";
    }
    for (int fd : trickling) {
      std::string junk;
      EXPECT_TRUE(read_to_end(fd, deadline, &junk)) << "a trickling connection is still open";
    }
    std::printf("all %d slow connections closed by the server %.2f s after they opened (read timeout %.1f s)\n",
                kIdle + kTrickling, std::chrono::duration<double>(Clock::now() - opened).count(),
                o.read_timeout_s);
  }
  for (int fd : idle) ::close(fd);
  for (int fd : trickling) ::close(fd);
  EXPECT_TRUE(is_ok_page(get(port, "/")));
}

TEST(WebPageServer, AConnectionBeyondTheLimitIsRefusedAtOnceNotQueued) {
  WebPageOptions o;
  o.port = 0;
  o.max_connections = 4;
  o.read_timeout_s = 60;  // the held connections outlast the test: only a refusal answers
  std::unique_ptr<WebPageServer> server;
  ASSERT_TRUE(WebPageServer::Start(o, &server).ok());
  const int port = server->port();
  // Accepted in order, so these four take every slot before the fifth comes.
  std::vector<int> held;
  for (int i = 0; i < o.max_connections; ++i) held.push_back(connect_loopback(port));
  for (int fd : held) ASSERT_GE(fd, 0);
  const Response refused = get(port, "/");
  EXPECT_TRUE(refused.completed) << "a connection beyond the limit waited";
  EXPECT_EQ(refused.text.rfind("HTTP/1.1 503", 0), 0u) << refused.text;
  // A slot freed is taken again: the server sees the close at once.
  ::close(held.back());
  held.pop_back();
  Response page;
  const auto deadline = Clock::now() + std::chrono::milliseconds(kClientTimeoutMs);
  while (!is_ok_page(page) && Clock::now() < deadline) page = get(port, "/");
  EXPECT_TRUE(is_ok_page(page)) << page.text.substr(0, 200);
  for (int fd : held) ::close(fd);
}

TEST(WebPageServer, BadOptionsAreRefused) {
  std::unique_ptr<WebPageServer> server;
  WebPageOptions o;
  o.port = 0;
  o.max_connections = 0;
  EXPECT_FALSE(WebPageServer::Start(o, &server).ok());
  o.max_connections = 4;
  o.read_timeout_s = 0;
  EXPECT_FALSE(WebPageServer::Start(o, &server).ok());
}

}  // namespace
}  // namespace gazeflow
