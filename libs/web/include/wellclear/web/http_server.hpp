#pragma once

// A dashboard's HTTP server (cpp-httplib, its own threads): embedded static
// files, JSON and text documents built per request, Server-Sent Event
// streams at a fixed rate, and a JSON 404 for anything else, any method.
// Register routes, Bind, Start; Stop ends open streams and joins.

#include <spdlog/logger.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <thread>

#include "wellclear/core/result.hpp"

namespace httplib {
class Server;
}  // namespace httplib

namespace wellclear::web {

/// One embedded file.
struct Asset {
  std::string_view name;          ///< file name, served at "/<name>" ("/" for index.html)
  std::string_view content_type;  ///< by extension
  std::string_view data;
};

/// A request's query parameters, as httplib holds them.
using QueryParams = std::multimap<std::string, std::string>;

/// {"error": message}, the body of every 4xx answer.
std::string ErrorJson(const std::string& message);

/// Calls `each(name, value)` for every parameter of a query, in order. A
/// name not in `allowed` is the Error "unknown parameter 'x' (allowed: a,
/// b)", a repeated one "x: given more than once"; an Error of `each` is
/// returned as it is.
Result<void> ForEachParam(
    const QueryParams& params, std::initializer_list<std::string_view> allowed,
    const std::function<Result<void>(const std::string& name, const std::string& value)>& each);

/// A parameter's value as a whole, non-negative number of nanoseconds;
/// anything else is the Error "NAME: expected an integer number of
/// nanoseconds, got \"VALUE\"".
Result<std::int64_t> ParseNanoseconds(const std::string& name, const std::string& value);

/// Who may call a route: anyone, or a client with the server's bearer
/// token (RequireToken) when one is set.
enum class Access { kOpen, kToken };

/// A query route's answer: its body and content type, or an Error (400).
struct Document {
  std::string body;
  std::string content_type = "application/json";
  int status = 200;
};

class HttpServer {
 public:
  explicit HttpServer(std::shared_ptr<spdlog::logger> log);
  /// Stops (when running) and joins.
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// Every asset at "/<name>", index.html also at "/".
  void ServeAssets(std::span<const Asset> assets);
  /// GET `path`: the JSON document `make` returns, never cached.
  void ServeJson(const std::string& path, std::function<std::string()> make);
  /// GET `path?...`: the JSON document for the query, or 400 with the
  /// error's message (and `on_bad_request` called).
  void ServeJsonQuery(const std::string& path,
                      std::function<Result<std::string>(const QueryParams&)> make,
                      std::function<void()> on_bad_request, Access access = Access::kOpen);
  /// GET (or POST, `post`) `path?...`: the document for the query, or 400
  /// with the error's message (and `on_bad_request` called).
  void ServeQuery(const std::string& path, bool post,
                  std::function<Result<Document>(const QueryParams&)> make,
                  std::function<void()> on_bad_request, Access access);
  /// Routes registered with Access::kToken answer 401 unless the request
  /// has "Authorization: Bearer <token>". An empty token: no check.
  void RequireToken(std::string token);
  /// GET `path`: the text `make` returns, as `content_type`.
  void ServeText(const std::string& path, std::string content_type,
                 std::function<std::string()> make);
  /// GET `path`: a text/event-stream of one "data: <make()>" event per
  /// period, the first at once, until the client goes or Stop().
  void ServeEvents(const std::string& path, std::chrono::nanoseconds period,
                   std::function<std::string()> make);

  /// Binds `host`:`port` (0 = any free port); returns the port bound.
  Result<int> Bind(const std::string& host, int port);
  /// Adds the 404 for every other path and serves on its own threads until
  /// Stop(). Routes are registered before.
  void Start();
  /// Ends open streams, stops serving, joins. Idempotent.
  void Stop();

 private:
  /// Sleeps until `deadline` or Stop(); false once stopped.
  bool SleepUntil(std::chrono::steady_clock::time_point deadline);

  std::unique_ptr<httplib::Server> server_;
  std::string token_;
  std::thread thread_;
  std::shared_ptr<spdlog::logger> log_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopped_ = false;
};

}  // namespace wellclear::web
