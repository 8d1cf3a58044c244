// What the browser tests share: Debian's headless Chromium on a fresh
// profile, the monitor's dashboard port from its log, wellclear-topic
// publishers, and a same-origin proxy that puts a script of the test's in
// front of the page's own (the map is a canvas, whose labels are in no DOM:
// the script reads what the page exposes and writes it into a <pre> that
// --dump-dom shows).
#pragma once

#include <httplib.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "../bus/loopback_env.hpp"
#include "../integration/subprocess.hpp"
#include "../integration/temp_dir.hpp"

namespace wellclear::integration::browser {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

/// The chromium executable on PATH, or nothing.
inline std::optional<fs::path> FindChromium() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir) / "chromium";
    if (!dir.empty() && ::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return std::nullopt;
}

/// `wellclear-topic pub` of one sample, kept until SIGTERM.
inline std::unique_ptr<Subprocess> Publish(const std::string& topic, const std::string& sample,
                                           const std::string& rate_hz, const std::string& count) {
  return std::make_unique<Subprocess>(std::vector<std::string>{
      WELLCLEAR_TOPIC_EXE, "--domain", bus::testing::Domain(), "pub", topic, "--json", sample,
      "--rate", rate_hz, "--count", count, "--linger", "-1"});
}

/// The port of "dashboard: http://127.0.0.1:PORT/" in the monitor's log.
inline std::optional<int> DashboardPort(Subprocess& monitor) {
  if (!monitor.WaitForStderr("dashboard: http://127.0.0.1:", 20s)) return std::nullopt;
  std::smatch m;
  const std::string& err = monitor.err();
  if (!std::regex_search(err, m, std::regex(R"(dashboard: http://127\.0\.0\.1:(\d+)/)"))) {
    return std::nullopt;
  }
  return std::stoi(m[1].str());
}

/// GET /api/snapshot; a null json when it failed.
inline nlohmann::json Snapshot(httplib::Client& http) {
  const httplib::Result r = http.Get("/api/snapshot");
  if (!r || r->status != 200) return nullptr;
  return nlohmann::json::parse(r->body, nullptr, /*allow_exceptions=*/false);
}

/// Chromium, headless, on a fresh profile and HOME, for `budget_ms` of
/// virtual time (≤ 0: none, real time), killed after 60 s by coreutils timeout — which signals its
/// whole process group, so no renderer or zygote outlives it.
inline Completed RunChromium(const fs::path& chromium, const TempDir& dir,
                             const std::string& profile, std::vector<std::string> action,
                             const std::string& url, int budget_ms = 3000) {
  const fs::path user_data = dir.path() / profile;
  fs::create_directories(user_data);
  std::vector<std::string> argv = {"/usr/bin/env",
                                   "HOME=" + dir.path().string(),
                                   "/usr/bin/timeout",
                                   "--kill-after=5",
                                   "60",
                                   chromium.string(),
                                   "--headless",
                                   "--no-sandbox",
                                   "--disable-gpu",
                                   "--no-first-run",
                                   "--disable-background-networking",
                                   "--disable-component-update",
                                   "--disable-sync",
                                   "--user-data-dir=" + user_data.string(),
                                   "--window-size=1400,900"};
  // budget_ms ≤ 0: real time (an open event stream holds virtual time).
  if (budget_ms > 0) argv.push_back("--virtual-time-budget=" + std::to_string(budget_ms));
  argv.insert(argv.end(), action.begin(), action.end());
  argv.push_back(url);
  return RunToCompletion(argv, 75s);
}

/// An httplib server on 127.0.0.1 (a free port) on a thread of its own,
/// stopped when destroyed; handlers first, then Start().
class LocalServer {
 public:
  LocalServer() = default;
  ~LocalServer() {
    server_.stop();
    if (thread_.joinable()) thread_.join();
  }
  LocalServer(const LocalServer&) = delete;
  LocalServer& operator=(const LocalServer&) = delete;
  httplib::Server& server() { return server_; }
  void Start() {
    // One request a connection: Chromium's kept-alive connections would
    // otherwise hold the server's threads while a later run waits.
    server_.set_keep_alive_max_count(1);
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
  }
  [[nodiscard]] int port() const { return port_; }

 private:
  httplib::Server server_;
  std::thread thread_;
  int port_ = -1;
};

/// A same-origin proxy of the monitor's dashboard on 127.0.0.1: every GET
/// and POST passed on as it is, the page itself with `script` (a <script>
/// element) first in <head>.
class InjectingProxy {
 public:
  InjectingProxy(int monitor_port, std::string script)
      : monitor_port_(monitor_port), script_(std::move(script)) {
    http_.server().Get(".*", [this](const httplib::Request& req, httplib::Response& res) {
      std::string target = req.path;
      std::string separator = "?";
      for (const auto& [key, value] : req.params) {
        target += separator + key + "=" + value;
        separator = "&";
      }
      httplib::Client upstream("127.0.0.1", monitor_port_);
      upstream.set_read_timeout(5s);
      const httplib::Result r = upstream.Get(target);
      if (!r) {
        res.status = 502;
        return;
      }
      std::string body = r->body;
      if (req.path == "/" || req.path == "/index.html") {
        const std::size_t head = body.find("<head>");
        if (head != std::string::npos) body.insert(head + 6, script_);
      }
      res.status = r->status;
      res.set_content(body, r->get_header_value("Content-Type").c_str());
    });
    // POSTs (acknowledgements, replay controls) with their query and headers.
    http_.server().Post(".*", [this](const httplib::Request& req, httplib::Response& res) {
      std::string target = req.path;
      std::string separator = "?";
      for (const auto& [key, value] : req.params) {
        target += separator + key + "=" + httplib::detail::encode_query_param(value);
        separator = "&";
      }
      httplib::Client upstream("127.0.0.1", monitor_port_);
      upstream.set_read_timeout(5s);
      httplib::Headers headers;
      if (req.has_header("Authorization")) {
        headers.emplace("Authorization", req.get_header_value("Authorization"));
      }
      const httplib::Result r = upstream.Post(target, headers, req.body, "text/plain");
      if (!r) {
        res.status = 502;
        return;
      }
      res.status = r->status;
      res.set_content(r->body, r->get_header_value("Content-Type").c_str());
    });
    http_.Start();
  }
  [[nodiscard]] int port() const { return http_.port(); }
  [[nodiscard]] std::string Url(const std::string& query) const {
    return "http://127.0.0.1:" + std::to_string(port()) + "/" + query;
  }

 private:
  int monitor_port_;
  std::string script_;
  LocalServer http_;  // last: stopped before the rest goes
};

/// The JSON text of <pre id="ID"> in a dumped DOM (which escapes &, < and >
/// only), parsed; a discarded json when there is none or it is not JSON.
inline nlohmann::json PreJson(const std::string& dom, const std::string& id) {
  std::smatch m;
  if (!std::regex_search(dom, m, std::regex("<pre id=\"" + id + "\"[^>]*>([^<]*)</pre>"))) {
    return nlohmann::json(nlohmann::json::value_t::discarded);
  }
  std::string text = m[1].str();
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}}) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + 1))
      text.replace(at, from.size(), to);
  }
  return nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
}

}  // namespace wellclear::integration::browser
