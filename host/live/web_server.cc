// cpp-httplib server of the instructor page.
#include "host/live/web_server.h"

#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "host/live/web_assets.h"

namespace gazeflow {

struct WebPageServer::Impl {
  httplib::Server server;
  std::thread thread;
};

namespace {

const char* content_type(const std::string& name) {
  if (name.ends_with(".html")) return "text/html; charset=utf-8";
  if (name.ends_with(".js")) return "text/javascript; charset=utf-8";
  if (name.ends_with(".css")) return "text/css; charset=utf-8";
  return "application/octet-stream";
}

}  // namespace

Status WebPageServer::Start(const WebPageOptions& options, std::unique_ptr<WebPageServer>* out) {
  std::unique_ptr<WebPageServer> s(new WebPageServer);
  s->impl_ = std::make_unique<Impl>();
  httplib::Server& http = s->impl_->server;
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
  s->impl_->thread = std::thread([&http] { http.listen_after_bind(); });
  *out = std::move(s);
  return Status::Ok();
}

WebPageServer::~WebPageServer() {
  if (!impl_) return;
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

}  // namespace gazeflow
