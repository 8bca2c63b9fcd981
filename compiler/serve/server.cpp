// The HTTP side of the playground (cpp-httplib 0.11, Debian's libcpp-httplib): the embedded page, the JSON
// endpoints, the limits. cpp-httplib uses exceptions inside; none crosses this file: the exception handler
// answers 500, and HandleApi does not throw.
#include <fcntl.h>
#include <httplib.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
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

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAsan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif
#else
constexpr bool kAsan = false;
#endif

bool WriteAll(int fd, const std::string& s) {
  size_t at = 0;
  while (at < s.size()) {
    ssize_t n = write(fd, s.data() + at, s.size() - at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    at += size_t(n);
  }
  return true;
}

}  // namespace

// The child computes the answer and writes "status\ntype\nbody" to a pipe; the parent waits for it until the
// deadline. Only the forking thread exists in the child, which runs the compiler and the VM (glibc's malloc is
// safe after fork) and leaves with _exit.
Response HandleApiIsolated(const std::string& path, const std::string& body, const Limits& limits) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return {500, "application/json", ErrorBody("internal error: no pipe")};
  pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return {503, "application/json", ErrorBody("busy: cannot start a worker process, try again")};
  }
  if (pid == 0) {
    close(fds[0]);
    if (!kAsan && limits.maxMemory) {
      rlimit rl{limits.maxMemory, limits.maxMemory};
      setrlimit(RLIMIT_AS, &rl);
    }
    Response r;
    try {
      r = HandleApi(path, body, limits);
    } catch (...) {
      r = {500, "application/json", ErrorBody("internal error: out of memory (the limit is " +
                                              std::to_string(limits.maxMemory >> 20) + " MB)")};
    }
    bool ok = WriteAll(fds[1], std::to_string(r.status) + "\n" + r.type + "\n" + r.body);
    _exit(ok ? 0 : 1);
  }
  close(fds[1]);
  const int seconds = path == "/api/trade" ? 3 * limits.maxSeconds : limits.maxSeconds;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  std::string out;
  bool timedOut = false;
  char buf[65536];
  for (;;) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      timedOut = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    int k = poll(&p, 1, int(std::min<long long>(left, 1000)));
    if (k < 0 && errno == EINTR) continue;
    if (k < 0) break;
    if (k == 0) continue;
    ssize_t n = read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // EOF: the child is done
    out.append(buf, size_t(n));
  }
  close(fds[0]);
  if (timedOut) kill(pid, SIGKILL);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timedOut)
    return {504, "application/json", ErrorBody("the request took longer than the limit of " + std::to_string(seconds) +
                                               " s and was stopped")};
  size_t a = out.find('\n'), b = a == std::string::npos ? a : out.find('\n', a + 1);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || b == std::string::npos)
    return {500, "application/json", ErrorBody("internal error: the worker process died (out of memory? the limit is " +
                                               std::to_string(limits.maxMemory >> 20) + " MB)")};
  Response r;
  r.status = std::atoi(out.substr(0, a).c_str());
  r.type = out.substr(a + 1, b - a - 1);
  r.body = out.substr(b + 1);
  return r;
}

bool Run(const Options& options, const std::function<void(const std::string& url)>& onListening, std::string& error) {
  httplib::Server server;
  std::atomic<int> busy{0};
  const Limits limits = options.limits;
  const bool loopback = IsLoopback(options.host);

  server.set_payload_max_length(limits.maxBody);
  // SO_REUSEADDR only (cpp-httplib's default adds SO_REUSEPORT, which lets a second server bind a port in use).
  server.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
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
    Response r = HandleApiIsolated(req.path, req.body, limits);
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
