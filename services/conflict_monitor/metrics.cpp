#include "metrics.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <sstream>
#include <utility>

namespace wellclear::conflict_monitor {
namespace {

constexpr const char* kPrefix = "wellclear_monitor_";

// Numbers as Prometheus reads them: shortest round-trip form, NaN and ±Inf
// spelled its way.
std::string Number(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "+Inf" : "-Inf";
  std::array<char, 32> buffer{};
  const auto end =
      std::to_chars(buffer.data(), buffer.data() + buffer.size(), value, std::chars_format::general)
          .ptr;
  return std::string(buffer.data(), end);
}

class Page {
 public:
  void Header(const std::string& name, const char* type, const char* help) {
    out_ << "# HELP " << kPrefix << name << ' ' << help << '\n';
    out_ << "# TYPE " << kPrefix << name << ' ' << type << '\n';
  }
  void Sample(const std::string& name, const std::string& labels, const std::string& value) {
    out_ << kPrefix << name;
    if (!labels.empty()) out_ << '{' << labels << '}';
    out_ << ' ' << value << '\n';
  }
  template <typename N>
  void Single(const std::string& name, const char* type, const char* help, N value) {
    Header(name, type, help);
    Sample(name, "", std::to_string(value));
  }
  [[nodiscard]] std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

// Label values here are topic short names and level names: no characters
// that need escaping, but keep the rule in one place.
std::string Label(const char* name, const std::string& value) {
  std::string escaped;
  for (char c : value) {
    if (c == '\\' || c == '"') escaped += '\\';
    if (c == '\n') {
      escaped += "\\n";
      continue;
    }
    escaped += c;
  }
  return std::string(name) + "=\"" + escaped + '"';
}

}  // namespace

Histogram::Histogram(std::vector<double> upper_bounds)
    : bounds_(std::move(upper_bounds)), counts_(bounds_.size() + 1, 0) {
  std::sort(bounds_.begin(), bounds_.end());
}

void Histogram::Observe(double value) {
  const auto i = static_cast<std::size_t>(std::lower_bound(bounds_.begin(), bounds_.end(), value) -
                                          bounds_.begin());
  ++counts_[i];
  sum_ += value;
  ++count_;
}

std::string RenderMetrics(const MonitorMetrics& m) {
  Page page;
  page.Header("alerts_active", "gauge", "Encounters in progress, by their current level.");
  for (std::size_t level = 1; level < kAlertLevelNames.size(); ++level) {
    page.Sample("alerts_active", Label("level", std::string(kAlertLevelNames[level])),
                std::to_string(m.active_by_level[level]));
  }
  page.Header("alerts_begun_total", "counter",
              "Encounters that were at each level (counted once per encounter and level).");
  for (std::size_t level = 1; level < kAlertLevelNames.size(); ++level) {
    page.Sample("alerts_begun_total", Label("level", std::string(kAlertLevelNames[level])),
                std::to_string(m.reached_by_level[level]));
  }
  page.Single("alerts_published_total", "counter", "ConflictAlert samples written.",
              m.alerts_published);
  page.Single("cycles_total", "counter", "Evaluation cycles run.", m.cycles);
  page.Single("pairs_checked_total", "counter",
              "Vehicle-vehicle and vehicle-track pairs assessed (within reach).", m.pairs_checked);

  page.Header("cycle_seconds", "histogram", "Time of one evaluation cycle, seconds.");
  std::uint64_t cumulative = 0;
  const Histogram& h = m.cycle_seconds;
  for (std::size_t i = 0; i < h.upper_bounds().size(); ++i) {
    cumulative += h.counts()[i];
    page.Sample("cycle_seconds_bucket", Label("le", Number(h.upper_bounds()[i])),
                std::to_string(cumulative));
  }
  page.Sample("cycle_seconds_bucket", Label("le", "+Inf"), std::to_string(h.count()));
  page.Sample("cycle_seconds_sum", "", Number(h.sum()));
  page.Sample("cycle_seconds_count", "", std::to_string(h.count()));

  page.Header("samples_received_total", "counter", "Valid samples taken, by topic.");
  for (const TopicSamples& t : m.samples) {
    page.Sample("samples_received_total", Label("topic", t.topic), std::to_string(t.received));
  }
  page.Header("samples_rejected_total", "counter",
              "Samples rejected by validation at the bus, by topic.");
  for (const TopicSamples& t : m.samples) {
    page.Sample("samples_rejected_total", Label("topic", t.topic), std::to_string(t.rejected));
  }
  page.Single("peers_alive", "gauge", "Other services heard on wellclear/status and alive.",
              m.peers_alive);
  page.Single("vehicles_alive", "gauge", "Vehicles heard within the staleness.", m.vehicles_alive);
  page.Single("tracks", "gauge", "Tracks that are not a live vehicle.", m.tracks);
  page.Single("truth_objects", "gauge", "Ground-truth objects (simulation only).", m.truth_objects);
  page.Header("true_min_clearance_meters", "gauge",
              "Smallest true clearance of any vehicle from a truth object now (NaN: no truth).");
  page.Sample("true_min_clearance_meters", "",
              Number(m.true_min_clearance_m.value_or(std::nan(""))));
  page.Single("true_losses_of_separation_total", "counter",
              "Episodes of a vehicle's true distance from a truth object below r_s + r_truth.",
              m.true_losses_of_separation);
  page.Single("http_bad_requests_total", "counter", "HTTP requests answered with 400.",
              m.http_bad_requests);
  if (m.history) {
    page.Single("history_ok", "gauge", "1 while the alert history is writable, else 0.",
                m.history->ok ? 1 : 0);
    page.Single("history_events_written_total", "counter",
                "Alert lifecycle events committed to the history.", m.history->written);
    page.Single("history_events_pending", "gauge",
                "Events waiting to be committed (a failing database holds them).",
                m.history->pending);
    page.Single("history_events_dropped_total", "counter",
                "Events lost to a full queue while the database failed.", m.history->dropped);
  }
  return page.str();
}

}  // namespace wellclear::conflict_monitor
