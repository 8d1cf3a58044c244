#include "wellclear/web/http_server.hpp"

#include <algorithm>
#include <charconv>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

// Last: httplib.h brings <resolv.h>, whose `_res` macro breaks Eigen's
// headers when they come after it.
#include <httplib.h>

namespace wellclear::web {
namespace {

constexpr const char* kJson = "application/json";
/// HTTP worker threads: one per open connection, dashboards' streams included.
constexpr std::size_t kHttpWorkers = 32;

void SendError(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content(ErrorJson(message), kJson);
}

// Whether the request carries "Authorization: Bearer <token>" (compared in
// time independent of where the first difference is).
bool HasToken(const httplib::Request& req, const std::string& token) {
  const std::string header = req.get_header_value("Authorization");
  const std::string expected = "Bearer " + token;
  if (header.size() != expected.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < header.size(); ++i) {
    diff |= static_cast<unsigned char>(header[i] ^ expected[i]);
  }
  return diff == 0;
}

}  // namespace

std::string ErrorJson(const std::string& message) {
  return nlohmann::json{{"error", message}}.dump();
}

Result<void> ForEachParam(
    const QueryParams& params, std::initializer_list<std::string_view> allowed,
    const std::function<Result<void>(const std::string& name, const std::string& value)>& each) {
  std::vector<std::string_view> seen;
  for (const auto& [name, value] : params) {
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::string list;
      for (const std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      return Error{"unknown parameter '" + name + "' (allowed: " + list + ")"};
    }
    if (std::find(seen.begin(), seen.end(), name) != seen.end()) {
      return Error{name + ": given more than once"};
    }
    seen.emplace_back(name);
    if (Result<void> r = each(name, value); !r) return r;
  }
  return {};
}

Result<std::int64_t> ParseNanoseconds(const std::string& name, const std::string& value) {
  std::int64_t v = 0;
  const char* end = value.data() + value.size();
  const auto [ptr, ec] = std::from_chars(value.data(), end, v);
  if (value.empty() || ec != std::errc() || ptr != end || v < 0) {
    return Error{name + ": expected an integer number of nanoseconds, got \"" + value + "\""};
  }
  return v;
}

HttpServer::HttpServer(std::shared_ptr<spdlog::logger> log)
    : server_(std::make_unique<httplib::Server>()), log_(std::move(log)) {
  httplib::Server& s = *server_;
  // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, which lets a
  // second server bind the same port silently and share its connections.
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
}

HttpServer::~HttpServer() { Stop(); }

void HttpServer::ServeAssets(std::span<const Asset> assets) {
  for (const Asset& asset : assets) {
    const std::string path = asset.name == "index.html" ? "/" : "/" + std::string(asset.name);
    auto serve = [asset](const httplib::Request&, httplib::Response& res) {
      res.set_content(asset.data.data(), asset.data.size(),
                      std::string(asset.content_type).c_str());
    };
    server_->Get(path, serve);
    if (path == "/") server_->Get("/index.html", serve);
  }
}

void HttpServer::ServeJson(const std::string& path, std::function<std::string()> make) {
  server_->Get(path, [make = std::move(make)](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(make(), kJson);
  });
}

void HttpServer::ServeJsonQuery(const std::string& path,
                                std::function<Result<std::string>(const QueryParams&)> make,
                                std::function<void()> on_bad_request, Access access) {
  ServeQuery(
      path, false,
      [make = std::move(make)](const QueryParams& params) -> Result<Document> {
        Result<std::string> json = make(params);
        if (!json) return json.error();
        return Document{std::move(json).value()};
      },
      std::move(on_bad_request), access);
}

void HttpServer::RequireToken(std::string token) { token_ = std::move(token); }

void HttpServer::ServeQuery(const std::string& path, bool post,
                            std::function<Result<Document>(const QueryParams&)> make,
                            std::function<void()> on_bad_request, Access access) {
  auto handler = [this, access, make = std::move(make), bad = std::move(on_bad_request)](
                     const httplib::Request& req, httplib::Response& res) {
    if (access == Access::kToken && !token_.empty() && !HasToken(req, token_)) {
      res.set_header("WWW-Authenticate", "Bearer");
      SendError(res, 401, "this resource needs the header \"Authorization: Bearer <token>\"");
      return;
    }
    const Result<Document> document = make(req.params);
    if (!document) {
      if (bad) bad();
      SendError(res, 400, document.error().message);
      return;
    }
    res.status = document.value().status;
    res.set_header("Cache-Control", "no-store");
    res.set_content(document.value().body, document.value().content_type);
  };
  if (post) {
    server_->Post(path, std::move(handler));
  } else {
    server_->Get(path, std::move(handler));
  }
}

void HttpServer::ServeText(const std::string& path, std::string content_type,
                           std::function<std::string()> make) {
  server_->Get(path, [type = std::move(content_type), make = std::move(make)](
                         const httplib::Request&, httplib::Response& res) {
    res.set_content(make(), type);
  });
}

void HttpServer::ServeEvents(const std::string& path, std::chrono::nanoseconds period,
                             std::function<std::string()> make) {
  server_->Get(path, [this, period, make = std::move(make)](const httplib::Request&,
                                                            httplib::Response& res) {
    res.set_header("Cache-Control", "no-cache");
    // One event per period, the first at once; ends when the client goes
    // (a write fails) or the server stops.
    auto next =
        std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
    res.set_chunked_content_provider(
        "text/event-stream", [this, period, next, make](std::size_t, httplib::DataSink& sink) {
          if (!SleepUntil(*next)) return false;
          const std::string event = "data: " + make() + "\n\n";
          const auto now = std::chrono::steady_clock::now();
          *next = std::max(*next + period, now);
          return sink.write(event.data(), event.size());
        });
  });
}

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
  // Anything else, any method: 404 with a JSON body (httplib tries routes in
  // registration order, so this comes last).
  auto not_found = [](const httplib::Request& req, httplib::Response& res) {
    SendError(res, 404, "no such resource: " + req.method + " " + req.path);
  };
  httplib::Server& s = *server_;
  s.Get(".*", not_found);
  s.Post(".*", not_found);
  s.Put(".*", not_found);
  s.Patch(".*", not_found);
  s.Delete(".*", not_found);
  s.Options(".*", not_found);
  thread_ = std::thread([this] {
    if (!server_->listen_after_bind()) log_->error("http: the server stopped with an error");
  });
}

void HttpServer::Stop() {
  {
    const std::lock_guard lock(mutex_);
    stopped_ = true;
  }
  wake_.notify_all();
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

bool HttpServer::SleepUntil(std::chrono::steady_clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  wake_.wait_until(lock, deadline, [&] { return stopped_; });
  return !stopped_;
}

}  // namespace wellclear::web
