// Serves the instructor page (gazeflow live --http PORT) with cpp-httplib: the embedded files
// and config.json, which tells the page the broker's WebSocket URL and the topic root. The
// page then talks to the broker directly; this server never sees a result. Slow or idle
// clients cannot hold it: bounded connections, each on its own thread, with whole-request
// read and whole-response write deadlines.
#pragma once
#include <memory>
#include <string>

#include "base/status.h"

namespace gazeflow {

struct WebPageOptions {
  std::string bind = "127.0.0.1";  // only this machine unless told otherwise
  int port = 8080;                 // 0: any free port (tests)
  std::string broker_ws;           // ws://HOST:PORT of the broker's WebSocket listener
  std::string topic_root = "gazeflow";
  // Slow clients (docs/live.md, "The instructor page"): each connection is served on a thread
  // of its own, at most `max_connections` at once; one more is answered 503 and closed at
  // once, never queued behind the others. A request must arrive whole within
  // `read_timeout_s` of the connection's opening or of its previous response (an idle or
  // trickling client is closed then), and its response be written within `write_timeout_s`.
  int max_connections = 64;
  double read_timeout_s = 5;
  double write_timeout_s = 10;
  int max_requests_per_connection = 100;  // keep-alive: then the connection is closed

  Status Check() const;
};

class WebPageServer {
 public:
  // Binds and starts serving on a thread of its own; the error names the address and port.
  static Status Start(const WebPageOptions& options, std::unique_ptr<WebPageServer>* out);
  ~WebPageServer();  // stops serving and joins
  WebPageServer(const WebPageServer&) = delete;
  WebPageServer& operator=(const WebPageServer&) = delete;
  int port() const { return port_; }

  struct Impl;

 private:
  WebPageServer() = default;
  std::unique_ptr<Impl> impl_;
  int port_ = 0;
};

}  // namespace gazeflow
