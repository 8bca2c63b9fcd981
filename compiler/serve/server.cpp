// The HTTP side of the playground (cpp-httplib 0.11, Debian's libcpp-httplib): the embedded page, the JSON
// endpoints, the limits. cpp-httplib uses exceptions inside; none crosses this file: the exception handler
// answers 500, and HandleApi does not throw.
#include <httplib.h>

#include <atomic>
#include <nlohmann/json.hpp>

#include "compiler/serve/serve.h"

namespace hlslc::serve {

namespace {

std::string ErrorBody(const std::string& message) {
  return nlohmann::json{{"ok", false}, {"error", message}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

const char* StatusText(int status) {
  switch (status) {
    case 400: return "bad request";
    case 403: return "forbidden";
    case 404: return "not found";
    case 405: return "method not allowed: the endpoints take POST with a JSON body";
    case 413: return "request body too large";
    case 414: return "request URI too long";
    case 501: return "not implemented";
    case 503: return "busy: too many requests at once, try again";
    default: return "error";
  }
}

bool IsLoopback(const std::string& host) { return host == "127.0.0.1" || host == "localhost" || host == "::1"; }

// The host name of a Host header ("127.0.0.1:8080", "[::1]:8080", "localhost").
std::string HostName(const std::string& header) {
  if (!header.empty() && header[0] == '[') return header.substr(1, header.find(']') - 1);
  return header.substr(0, header.find(':'));
}

// Counts the requests that compile or render; beyond the limit a request is refused (503), not queued.
class JobSlot {
 public:
  JobSlot(std::atomic<int>& busy, int limit) : busy_(busy) { ok_ = ++busy_ <= limit; }
  ~JobSlot() { --busy_; }
  JobSlot(const JobSlot&) = delete;
  JobSlot& operator=(const JobSlot&) = delete;
  bool ok() const { return ok_; }

 private:
  std::atomic<int>& busy_;
  bool ok_ = false;
};

}  // namespace

bool Run(const Options& options, const std::function<void(const std::string& url)>& onListening, std::string& error) {
  httplib::Server server;
  std::atomic<int> busy{0};
  const Limits limits = options.limits;
  const bool loopback = IsLoopback(options.host);

  server.set_payload_max_length(limits.maxBody);
  server.set_read_timeout(10, 0);
  server.set_write_timeout(10, 0);
  server.set_default_headers({{"Cache-Control", "no-store"}, {"X-Content-Type-Options", "nosniff"}});
  // Bound to the loopback interface, the server answers only requests addressed to it by a loopback name: a
  // web page elsewhere cannot reach it through a DNS name that resolves to 127.0.0.1 (DNS rebinding).
  server.set_pre_routing_handler([loopback](const httplib::Request& req, httplib::Response& res) {
    if (loopback && req.has_header("Host") && !IsLoopback(HostName(req.get_header_value("Host")))) {
      res.status = 403;
      res.set_content(ErrorBody("this server answers only requests to 127.0.0.1 or localhost"), "application/json");
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  server.set_error_handler(httplib::Server::HandlerWithResponse([maxBody = limits.maxBody](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    std::string message = StatusText(res.status);
    if (res.status == 413) message += " (the limit is " + std::to_string(maxBody) + " bytes)";
    res.set_content(ErrorBody(message), "application/json");
    return httplib::Server::HandlerResponse::Handled;
  }));
  server.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    res.status = 500;
    res.set_content(ErrorBody("internal error"), "application/json");
  });

  server.Get(R"(/api/.*)", [](const httplib::Request&, httplib::Response& res) {
    res.status = 405;
    res.set_header("Allow", "POST");
    res.set_content(ErrorBody(StatusText(405)), "application/json");
  });
  server.Post(R"(/api/.*)", [&busy, limits](const httplib::Request& req, httplib::Response& res) {
    JobSlot slot(busy, limits.maxJobs);
    if (!slot.ok()) {
      res.status = 503;
      res.set_header("Retry-After", "1");
      res.set_content(ErrorBody(StatusText(503)), "application/json");
      return;
    }
    Response r = HandleApi(req.path, req.body, limits);
    res.status = r.status;
    res.set_content(r.body, r.type.c_str());
  });
  server.Get(R"(/.*)", [](const httplib::Request& req, httplib::Response& res) {
    const Asset* a = FindAsset(req.path);
    if (!a) {
      res.status = 404;
      res.set_content(ErrorBody("no page '" + req.path + "' (the playground is at /)"), "application/json");
      return;
    }
    res.set_content(a->data.data(), a->data.size(), std::string(a->type).c_str());
  });

  int port = options.port;
  if (port == 0) {
    port = server.bind_to_any_port(options.host);
    if (port < 0) {
      error = "cannot bind to " + options.host;
      return false;
    }
  } else if (!server.bind_to_port(options.host, port)) {
    error = "cannot bind to " + options.host + ":" + std::to_string(port) + " (in use, or not an address of this machine)";
    return false;
  }
  std::string shown = options.host.find(':') != std::string::npos ? "[" + options.host + "]" : options.host;
  onListening("http://" + shown + ":" + std::to_string(port) + "/");
  if (!server.listen_after_bind()) {
    error = "the server stopped listening";
    return false;
  }
  return true;
}

}  // namespace hlslc::serve
