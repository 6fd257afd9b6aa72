// cpp-httplib server of the instructor page, with its connection handling replaced so that
// slow clients cannot stall it (docs/live.md, "The instructor page"). cpp-httplib 0.11 (Debian
// 12) runs each connection as a job of a fixed thread pool with an unbounded queue, and its
// read timeout applies to each recv: sixteen clients that send nothing, or a byte a second,
// hold every worker while new connections wait in the queue. Here a connection gets a worker
// of its own or is refused at once, and its whole request has one deadline.
#include "host/live/web_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "host/live/web_assets.h"

namespace gazeflow {
namespace {

using Clock = std::chrono::steady_clock;

// The page takes no uploads: a request body beyond this is refused (413) unread.
constexpr size_t kMaxBodyBytes = 64 * 1024;
// What a connection beyond max_connections is told before it is closed.
constexpr char kBusyResponse[] =
    "HTTP/1.1 503 Service Unavailable\r\nConnection: close\r\nContent-Length: 0\r\n\r\n";

// Set on the listening thread while it refuses a connection (ConnectionPool::enqueue runs
// that connection's job there, and GuardedServer::process_and_close_socket sees it).
thread_local bool t_refusing = false;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

// A connection's socket with deadlines instead of per-call timeouts, and a stop descriptor
// that ends every wait when the server stops.
class DeadlineStream : public httplib::Stream {
 public:
  DeadlineStream(int sock, int stop_fd, const WebPageOptions& o)
      : sock_(sock), stop_fd_(stop_fd), read_timeout_(seconds(o.read_timeout_s)),
        write_timeout_(seconds(o.write_timeout_s)) {}

  // The next request must arrive whole by now + read timeout; its response gets its own
  // deadline from its first write.
  void begin_request() {
    read_deadline_ = Clock::now() + read_timeout_;
    writing_ = false;
  }
  bool is_readable() const override { return pos_ < len_ || wait(POLLIN, read_deadline_); }
  bool is_writable() const override { return wait(POLLOUT, write_deadline()); }
  ssize_t read(char* ptr, size_t size) override {
    if (pos_ == len_) {
      if (!wait(POLLIN, read_deadline_)) return -1;
      const ssize_t n = ::recv(sock_, buffer_, sizeof buffer_, 0);
      if (n <= 0) return n;
      pos_ = 0;
      len_ = static_cast<size_t>(n);
    }
    const size_t n = std::min(size, len_ - pos_);
    std::memcpy(ptr, buffer_ + pos_, n);
    pos_ += n;
    return static_cast<ssize_t>(n);
  }
  using httplib::Stream::write;
  ssize_t write(const char* ptr, size_t size) override {
    if (!writing_) {
      writing_ = true;
      write_deadline_ = Clock::now() + write_timeout_;
    }
    if (!wait(POLLOUT, write_deadline_)) return -1;
    return ::send(sock_, ptr, size, MSG_NOSIGNAL | MSG_DONTWAIT);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    address(::getpeername, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    address(::getsockname, ip, port);
  }
  socket_t socket() const override { return sock_; }

 private:
  Clock::time_point write_deadline() const {
    return writing_ ? write_deadline_ : Clock::now() + write_timeout_;
  }
  // True when the socket is ready for `events` before `deadline`; false at the deadline or
  // when the server stops.
  bool wait(short events, Clock::time_point deadline) const {
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (left.count() <= 0) return false;
      pollfd fds[2] = {{sock_, events, 0}, {stop_fd_, POLLIN, 0}};
      const int n = ::poll(fds, 2, static_cast<int>(std::min<int64_t>(left.count() + 1, 60000)));
      if (n < 0 && errno != EINTR) return false;
      if (fds[1].revents != 0) return false;
      if (fds[0].revents != 0) return true;  // ready, or an error the next call reports
    }
  }
  template <class F>
  void address(F get, std::string& ip, int& port) const {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    ip.clear();
    port = 0;
    if (get(sock_, reinterpret_cast<sockaddr*>(&a), &len) != 0) return;
    char text[INET6_ADDRSTRLEN] = {};
    if (a.ss_family == AF_INET) {
      const auto* v4 = reinterpret_cast<const sockaddr_in*>(&a);
      ::inet_ntop(AF_INET, &v4->sin_addr, text, sizeof text);
      port = ntohs(v4->sin_port);
    } else if (a.ss_family == AF_INET6) {
      const auto* v6 = reinterpret_cast<const sockaddr_in6*>(&a);
      ::inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof text);
      port = ntohs(v6->sin6_port);
    }
    ip = text;
  }

  int sock_, stop_fd_;
  Clock::duration read_timeout_, write_timeout_;
  Clock::time_point read_deadline_, write_deadline_;
  bool writing_ = false;
  char buffer_[4096];
  size_t pos_ = 0, len_ = 0;
};

// cpp-httplib's task queue, bounded: at most `max` connection jobs at once, each on a thread
// of its own (started when first needed). A job beyond that is not queued: it runs at once on
// the listening thread with t_refusing set, which makes it answer 503 and close.
class ConnectionPool : public httplib::TaskQueue {
 public:
  explicit ConnectionPool(int max) : max_(static_cast<size_t>(max)) {}
  ~ConnectionPool() override { shutdown(); }

  void enqueue(std::function<void()> fn) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (busy_ < max_) {
        ++busy_;
        jobs_.push_back(std::move(fn));
        // busy_ counts jobs waiting or running: one thread per job, none waits for a thread.
        if (threads_.size() < busy_) threads_.emplace_back([this] { work(); });
        ready_.notify_one();
        return;
      }
    }
    t_refusing = true;
    fn();
    t_refusing = false;
  }
  void shutdown() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    ready_.notify_all();
    for (std::thread& t : threads_)
      if (t.joinable()) t.join();
  }

 private:
  void work() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      ready_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // stopping, nothing left
      std::function<void()> job = std::move(jobs_.front());
      jobs_.pop_front();
      lock.unlock();
      job();
      lock.lock();
      --busy_;
    }
  }

  const size_t max_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> threads_;  // only the listening thread adds to it
  size_t busy_ = 0;
  bool stopping_ = false;
};

// httplib::Server with the connection loop of its own: the request parser, routing and
// response writer stay cpp-httplib's (process_request), the socket and its deadlines are
// DeadlineStream's.
class GuardedServer : public httplib::Server {
 public:
  GuardedServer(const WebPageOptions& o, int stop_fd) : options_(o), stop_fd_(stop_fd) {
    set_payload_max_length(kMaxBodyBytes);
    new_task_queue = [max = o.max_connections] { return new ConnectionPool(max); };
  }
  // cpp-httplib listens with a backlog of 5: a burst of a few more connections than that (a
  // browser opens six; slow clients come in bursts) has its handshakes dropped and retried
  // after a second. Listening again on the bound socket only widens the queue (Linux).
  bool widen_backlog(int n) { return ::listen(svr_sock_, n) == 0; }

 private:
  // Called by cpp-httplib's accept loop (through the task queue) for each connection.
  bool process_and_close_socket(socket_t sock) override {
    bool ret = false;
    if (t_refusing) {
      (void)::send(sock, kBusyResponse, sizeof kBusyResponse - 1, MSG_NOSIGNAL | MSG_DONTWAIT);
    } else {
      DeadlineStream strm(sock, stop_fd_, options_);
      for (int n = 1; n <= options_.max_requests_per_connection; ++n) {
        strm.begin_request();
        if (!strm.is_readable()) break;  // nothing within the read timeout, or stopping
        bool closed = false;
        ret = process_request(strm, n == options_.max_requests_per_connection, closed, nullptr);
        if (!ret || closed) break;
      }
    }
    ::shutdown(sock, SHUT_RDWR);
    ::close(sock);
    return ret;
  }

  const WebPageOptions options_;
  const int stop_fd_;
};

const char* content_type(const std::string& name) {
  if (name.ends_with(".html")) return "text/html; charset=utf-8";
  if (name.ends_with(".js")) return "text/javascript; charset=utf-8";
  if (name.ends_with(".css")) return "text/css; charset=utf-8";
  return "application/octet-stream";
}

}  // namespace

struct WebPageServer::Impl {
  int stop_fd = -1;  // an eventfd: written once, at the stop
  std::unique_ptr<GuardedServer> server;
  std::thread thread;
};

Status WebPageOptions::Check() const {
  if (max_connections < 1) return Status::Error("web page: max_connections must be at least 1");
  if (!(read_timeout_s > 0) || !(write_timeout_s > 0))
    return Status::Error("web page: the read and write timeouts must be > 0 s");
  if (max_requests_per_connection < 1)
    return Status::Error("web page: max_requests_per_connection must be at least 1");
  return Status::Ok();
}

Status WebPageServer::Start(const WebPageOptions& options, std::unique_ptr<WebPageServer>* out) {
  if (Status c = options.Check(); !c.ok()) return c;
  std::unique_ptr<WebPageServer> s(new WebPageServer);
  s->impl_ = std::make_unique<Impl>();
  s->impl_->stop_fd = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (s->impl_->stop_fd < 0) return Status::Error(std::string("web page: eventfd: ") + std::strerror(errno));
  s->impl_->server = std::make_unique<GuardedServer>(options, s->impl_->stop_fd);
  httplib::Server& http = *s->impl_->server;
  const std::string config =
      nlohmann::json{{"broker_ws", options.broker_ws}, {"topic_root", options.topic_root}}.dump();
  http.Get("/config.json", [config](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(config, "application/json");
  });
  http.Get(R"(/([A-Za-z0-9_.-]*))", [](const httplib::Request& req, httplib::Response& res) {
    std::string name = req.matches[1];
    if (name.empty()) name = "index.html";
    const auto asset = web_asset(name);
    if (!asset) {
      res.status = 404;
      res.set_content("not found\n", "text/plain");
      return;
    }
    res.set_content(asset->data(), asset->size(), content_type(name));
  });
  const std::string where = options.bind + ":" + std::to_string(options.port);
  if (options.port == 0) {
    s->port_ = http.bind_to_any_port(options.bind);
    if (s->port_ < 0) return Status::Error("web page: cannot listen on " + options.bind);
  } else {
    if (!http.bind_to_port(options.bind, options.port))
      return Status::Error("web page: cannot listen on " + where + " (in use, or not this machine's address)");
    s->port_ = options.port;
  }
  if (!s->impl_->server->widen_backlog(options.max_connections))
    return Status::Error("web page: cannot listen on " + where + ": " + std::strerror(errno));
  s->impl_->thread = std::thread([&http] { http.listen_after_bind(); });
  *out = std::move(s);
  return Status::Ok();
}

WebPageServer::~WebPageServer() {
  if (!impl_) return;
  if (impl_->stop_fd >= 0) {
    const uint64_t one = 1;
    (void)!::write(impl_->stop_fd, &one, sizeof one);  // ends every connection's wait
  }
  if (impl_->server) impl_->server->stop();
  if (impl_->thread.joinable()) impl_->thread.join();
  impl_->server.reset();
  if (impl_->stop_fd >= 0) ::close(impl_->stop_fd);
}

}  // namespace gazeflow
