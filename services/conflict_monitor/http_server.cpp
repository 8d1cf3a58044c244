#include "http_server.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <utility>

#include "snapshot.hpp"
#include "web_assets.hpp"

// Last: httplib.h brings <resolv.h>, whose `_res` macro breaks Eigen's
// headers when they come after it.
#include <httplib.h>

namespace wellclear::conflict_monitor {
namespace {

constexpr const char* kJson = "application/json";
/// HTTP worker threads: one per open connection, dashboards' streams included.
constexpr std::size_t kHttpWorkers = 32;

void SendError(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content(ErrorJson(message), kJson);
}

}  // namespace

Result<StampNs> ParseAlertsQuery(const std::multimap<std::string, std::string>& params) {
  StampNs since = 0;
  bool seen = false;
  for (const auto& [name, value] : params) {
    if (name != "since") return Error{"unknown parameter '" + name + "' (allowed: since)"};
    if (seen) return Error{"since: given more than once"};
    seen = true;
    const char* end = value.data() + value.size();
    const auto [ptr, ec] = std::from_chars(value.data(), end, since);
    if (value.empty() || ec != std::errc() || ptr != end || since < 0) {
      return Error{"since: expected an integer number of nanoseconds, got \"" + value + "\""};
    }
  }
  return since;
}

HttpServer::HttpServer(DashboardState& state, double stream_rate_hz,
                       std::shared_ptr<spdlog::logger> log)
    : state_(state), server_(std::make_unique<httplib::Server>()), log_(std::move(log)) {
  httplib::Server& s = *server_;
  // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, which lets a
  // second monitor bind the same port silently and share its connections.
  s.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  // An open connection holds a worker while it sends nothing (a stalled
  // client, an idle keep-alive, every dashboard's event stream). httplib's
  // default of 8 workers and 5 s timeouts let 16 silent connections hold
  // /api/snapshot for 5 s (tests/faults): more workers, silence cut at 1 s.
  s.new_task_queue = [] { return new httplib::ThreadPool(kHttpWorkers); };
  s.set_read_timeout(1, 0);
  s.set_keep_alive_timeout(1);
  for (const WebAsset& asset : WebAssets()) {
    const std::string path = asset.name == "index.html" ? "/" : "/" + std::string(asset.name);
    auto serve = [asset](const httplib::Request&, httplib::Response& res) {
      res.set_content(asset.data.data(), asset.data.size(),
                      std::string(asset.content_type).c_str());
    };
    s.Get(path, serve);
    if (path == "/") s.Get("/index.html", serve);
  }
  s.Get("/api/snapshot", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(state_.Snapshot(), kJson);
  });
  s.Get("/api/alerts", [this](const httplib::Request& req, httplib::Response& res) {
    const Result<StampNs> since = ParseAlertsQuery(req.params);
    if (!since) {
      state_.CountBadRequest();
      SendError(res, 400, since.error().message);
      return;
    }
    res.set_header("Cache-Control", "no-store");
    res.set_content(state_.AlertsSince(since.value()), kJson);
  });
  s.Get("/metrics", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(state_.MetricsText(), "text/plain; version=0.0.4");
  });
  const auto period = std::chrono::nanoseconds(std::llround(1e9 / stream_rate_hz));
  s.Get("/api/stream", [this, period](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-cache");
    // One event per period, the first at once; ends when the client goes
    // (a write fails) or the server stops.
    auto next =
        std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
    res.set_chunked_content_provider(
        "text/event-stream", [this, period, next](std::size_t, httplib::DataSink& sink) {
          if (!state_.SleepUntil(*next)) return false;
          const std::string event = "data: " + state_.Snapshot() + "\n\n";
          const auto now = std::chrono::steady_clock::now();
          *next = std::max(*next + period, now);
          return sink.write(event.data(), event.size());
        });
  });
  // Anything else, any method: 404 with a JSON body.
  auto not_found = [](const httplib::Request& req, httplib::Response& res) {
    SendError(res, 404, "no such resource: " + req.method + " " + req.path);
  };
  s.Get(".*", not_found);
  s.Post(".*", not_found);
  s.Put(".*", not_found);
  s.Patch(".*", not_found);
  s.Delete(".*", not_found);
  s.Options(".*", not_found);
}

HttpServer::~HttpServer() { Stop(); }

Result<int> HttpServer::Bind(const std::string& host, int port) {
  if (port == 0) {
    const int bound = server_->bind_to_any_port(host);
    if (bound < 0) return Error{"http: cannot bind " + host + " to any port"};
    return bound;
  }
  if (!server_->bind_to_port(host, port)) {
    return Error{"http: cannot bind " + host + ":" + std::to_string(port) +
                 " (in use? --http-port 0 picks a free port)"};
  }
  return port;
}

void HttpServer::Start() {
  thread_ = std::thread([this] {
    if (!server_->listen_after_bind()) log_->error("http: the server stopped with an error");
  });
}

void HttpServer::Stop() {
  state_.Stop();
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace wellclear::conflict_monitor
