#include "feed_sources.hpp"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <stop_token>
#include <thread>
#include <utility>

#include "feed_plots.hpp"

#include "wellclear/config/text_proto.hpp"
#include "wellclear/core/format.hpp"
#include "wellclear/core/stop_sleep.hpp"
#include "wellclear/core/time.hpp"
#include "wellclear/feeds/aircraft_json.hpp"
#include "wellclear/feeds/backoff.hpp"
#include "wellclear/feeds/beast.hpp"
#include "wellclear/feeds/capture.hpp"
#include "wellclear/feeds/gdl90.hpp"
#include "wellclear/feeds/mode_s.hpp"
#include "wellclear/feeds/remote_id.hpp"
#include "wellclear/geo/units.hpp"
#include "wellclear/net/tcp.hpp"
#include "wellclear/net/udp.hpp"

namespace wellclear::surveillance {
namespace {

using std::chrono::milliseconds;

constexpr milliseconds kConnectTimeout{2000};
constexpr milliseconds kReceivePoll{200};
constexpr StampNs kForgetAircraftNs = 60'000'000'000;  // not heard for 60 s

// A decoder's per-reason refusal counters into `into`, as `prefix` + the
// reason's name, the reasons never seen left out.
template <typename Reason, std::size_t N>
void CopyRefusals(const std::array<std::int64_t, N>& rejected, const char* (*name)(Reason),
                  const std::string& prefix, std::map<std::string, std::int64_t>& into) {
  for (std::size_t r = 0; r < N; ++r) {
    if (rejected[r] > 0) into[prefix + name(static_cast<Reason>(r))] = rejected[r];
  }
}

}  // namespace

const char* FeedStateName(FeedState state) {
  switch (state) {
    case FeedState::kConnecting:
      return "CONNECTING";
    case FeedState::kConnected:
      return "CONNECTED";
    case FeedState::kDisconnected:
      return "DISCONNECTED";
    case FeedState::kFinished:
      return "FINISHED";
    case FeedState::kFailed:
      return "FAILED";
  }
  return "UNKNOWN";
}

// State shared by the feed threads and the tracker's cycle.
struct FeedSourcesState {
  FeedSourcesState(const FeedOptions& options, std::shared_ptr<spdlog::logger> logger)
      : convert(options), log(std::move(logger)) {}

  // A feed thread's view of its own entry.
  class Feed {
   public:
    Feed(FeedSourcesState& shared, std::size_t index) : shared_(shared), index_(index) {}
    void SetState(FeedState state, std::string detail = {}) {
      std::lock_guard lock(shared_.mutex);
      FeedStatus& s = shared_.status[index_];
      s.state = state;
      s.detail = std::move(detail);
      if (state == FeedState::kConnected) ++s.connects;
    }
    template <typename F>
    void Update(F&& change) {
      std::lock_guard lock(shared_.mutex);
      change(shared_.status[index_]);
    }
    // The report as a plot for the tracker (or counted outside the layer).
    void Report(const feeds::AircraftReport& report) {
      std::optional<tracking::Plot> plot = shared_.convert(report, name());
      {
        std::lock_guard lock(shared_.mutex);
        FeedStatus& s = shared_.status[index_];
        if (report.mlat) ++s.mlat;
        if (!plot) {
          ++s.outside_layer;
          return;
        }
        ++s.plots;
        shared_.plots.push_back(std::move(*plot));
      }
      Queued();
    }
    // A plot made by the feed itself (ASTERIX, Remote ID).
    void Plot(tracking::Plot plot) {
      {
        std::lock_guard lock(shared_.mutex);
        ++shared_.status[index_].plots;
        shared_.plots.push_back(std::move(plot));
      }
      Queued();
    }
    // A system track for the fusion (ASTERIX CAT062).
    void SystemTrack(tracking::SystemTrack track) {
      {
        std::lock_guard lock(shared_.mutex);
        shared_.system_tracks.push_back(std::move(track));
      }
      Queued();
    }
    // A decoder's refusal callback: "NAME: WHAT (REASON #N): message",
    // rate-limited by ShouldLog.
    template <typename DecoderError, typename Reason>
    auto Refusals(const char* what, const char* (*reason_name)(Reason)) {
      return [this, what, reason_name](const DecoderError& e, std::int64_t n) {
        if (ShouldLog(n))
          log().warn("{}: {} ({} #{}): {}", name(), what, reason_name(e.reason), n, e.message);
      };
    }
    // A decoder whose reports and refusals go to this feed.
    feeds::SbsDecoder Decoder() {
      return feeds::SbsDecoder([this](const feeds::AircraftReport& r) { Report(r); },
                               Refusals<feeds::SbsError>("line refused", feeds::SbsRejectName));
    }
    void Counters(const feeds::SbsCounters& counters) {
      Update([&](FeedStatus& s) { s.sbs = counters; });
    }
    [[nodiscard]] const std::string& name() const { return shared_.names[index_]; }
    spdlog::logger& log() { return *shared_.log; }

    // Wakes the tracker's loop, when it asked to be.
    void Queued() const {
      if (shared_.on_plots) shared_.on_plots();
    }

   private:
    FeedSourcesState& shared_;
    std::size_t index_;
  };

  Feed Add(const std::string& name) {
    names.push_back(name);
    status.push_back({});
    status.back().name = name;
    return {*this, names.size() - 1};
  }

  const ReportToPlot convert;
  std::shared_ptr<spdlog::logger> log;
  std::function<void()> on_plots;  // set before the threads start
  std::vector<std::string> names;  // fixed before the threads start
  mutable std::mutex mutex;        // guards status and plots
  std::vector<FeedStatus> status;
  std::vector<tracking::Plot> plots;
  std::vector<tracking::SystemTrack> system_tracks;
  std::vector<std::jthread> threads;  // last member: joined first
};

namespace {

using Feed = FeedSourcesState::Feed;

// What a TCP feed does with its bytes: SBS-1 lines, or Mode S frames.
class TcpStream {
 public:
  virtual ~TcpStream() = default;
  /// Bytes of the stream, all received at `now`.
  virtual void Take(std::string_view bytes, StampNs now) = 0;
  /// A new connection: a partial line or frame of the old one is dropped.
  virtual void Restart() = 0;
  /// Lines or frames taken so far (a connection that carried some was good).
  [[nodiscard]] virtual std::int64_t received() const = 0;
};

class SbsStream final : public TcpStream {
 public:
  explicit SbsStream(FeedSourcesState::Feed& feed) : feed_(feed), decoder_(feed.Decoder()) {}
  void Take(std::string_view bytes, StampNs now) override {
    decoder_.Feed(bytes, now);
    decoder_.Expire(now - kForgetAircraftNs);
    feed_.Counters(decoder_.counters());
  }
  void Restart() override { decoder_.Restart(); }
  [[nodiscard]] std::int64_t received() const override { return decoder_.counters().lines; }

 private:
  FeedSourcesState::Feed& feed_;
  feeds::SbsDecoder decoder_;
};

// Beast binary or AVR text → frames → the Mode S decoder → reports.
class ModeSStream final : public TcpStream {
 public:
  ModeSStream(FeedSourcesState::Feed& feed, bool beast, const ModeSFeedOptions& o,
              const std::optional<geo::Geodetic>& reference)
      : feed_(feed),
        beast_(beast),
        beast_splitter_(feed.Refusals<feeds::BeastError>("framing", feeds::BeastRejectName)),
        avr_splitter_(feed.Refusals<feeds::AvrError>("line refused", feeds::AvrRejectName)),
        decoder_(Config(o, reference), Reports(feed), Rejects(feed)) {}
  void Take(std::string_view bytes, StampNs now) override {
    const auto on_frame = [&](const feeds::RawFrame& f) {
      if (f.type != '1') decoder_.Decode(f.payload(), now, f.mlat);  // Mode A/C: no address
    };
    if (beast_) {
      beast_splitter_.Feed(bytes, on_frame);
    } else {
      avr_splitter_.Feed(bytes, on_frame);
    }
    decoder_.Expire(now - kForgetAircraftNs);
    feed_.Update([&](FeedStatus& s) {
      const feeds::ModeSCounters& c = decoder_.counters();
      s.frames = c.frames;
      s.frame_reports = c.reports;
      s.counters["mlat_frames"] = c.mlat;
      CopyRefusals(c.rejected, feeds::ModeSRejectName, "", s.frame_refused);
      if (beast_) {
        const feeds::BeastCounters& b = beast_splitter_.counters();
        for (const auto& [name, n] : {std::pair{"beast_receiver_id", b.receiver_id},
                                      {"beast_unknown_type", b.unknown_type},
                                      {"beast_broken", b.broken},
                                      {"beast_garbage", b.garbage_runs}}) {
          if (n > 0) s.frame_refused[name] = n;
        }
        s.counters["garbage_bytes"] = b.garbage_bytes;
        s.counters["mode_ac"] = b.mode_ac;
      } else {
        CopyRefusals(avr_splitter_.counters().rejected, feeds::AvrRejectName, "avr_",
                     s.frame_refused);
      }
    });
  }
  void Restart() override {
    beast_splitter_.Restart();
    avr_splitter_.Restart();
  }
  [[nodiscard]] std::int64_t received() const override { return decoder_.counters().frames; }

 private:
  static feeds::ModeSConfig Config(const ModeSFeedOptions& o,
                                   const std::optional<geo::Geodetic>& reference) {
    feeds::ModeSConfig c;
    if (reference) c.reference = feeds::LatLon{reference->latitude_deg, reference->longitude_deg};
    c.allow_surface = o.allow_surface;
    c.accept_mlat = o.accept_mlat;
    return c;
  }
  static feeds::ModeSDecoder::OnReport Reports(FeedSourcesState::Feed& feed) {
    return [&feed](const feeds::AircraftReport& r) { feed.Report(r); };
  }
  static feeds::ModeSDecoder::OnReject Rejects(FeedSourcesState::Feed& feed) {
    return [&feed](const feeds::ModeSError& e, std::int64_t n) {
      // A CRC failure is a receiver's everyday noise: counted, not logged.
      if (e.reason != feeds::ModeSReject::kBadCrc && ShouldLog(n)) {
        feed.log().warn("{}: frame refused ({} #{}): {}", feed.name(),
                        feeds::ModeSRejectName(e.reason), n, e.message);
      }
    };
  }
  FeedSourcesState::Feed& feed_;
  bool beast_;
  feeds::BeastSplitter beast_splitter_;
  feeds::AvrSplitter avr_splitter_;
  feeds::ModeSDecoder decoder_;
};

// A TCP feed's connection: connect, read into `stream`, reconnect with
// capped exponential backoff.
void RunTcp(const std::stop_token& stop, Feed& feed, const SbsFeedOptions& o, TcpStream& stream) {
  feeds::Backoff backoff(o.reconnect_initial_s, o.reconnect_max_s);
  std::int64_t failures = 0;
  std::string bytes;
  while (!stop.stop_requested()) {
    feed.SetState(FeedState::kConnecting);
    Result<net::TcpConnection> connection =
        net::TcpConnection::Connect(o.host, o.port, kConnectTimeout);
    if (connection) {
      feed.SetState(FeedState::kConnected);
      feed.log().info("{}: connected to {}:{}", feed.name(), o.host, o.port);
      failures = 0;
      stream.Restart();
      const std::int64_t received_before = stream.received();
      std::string lost;
      while (!stop.stop_requested()) {
        bytes.clear();
        Result<std::size_t> got = connection.value().Receive(bytes, kReceivePoll);
        if (!got) {
          lost = got.error().message;
          break;
        }
        if (got.value() == 0) continue;
        stream.Take(bytes, WallClockNowNs());
      }
      if (stop.stop_requested()) break;
      // A connection that carried data was a good one: retry soon again.
      if (stream.received() > received_before) backoff.Reset();
      connection = Error{lost};
      feed.log().warn("{}: connection lost: {}", feed.name(), lost);
    }
    const double wait_s = backoff.Next();
    ++failures;
    const std::string detail =
        connection.error().message + "; retry in " + FormatNumber(wait_s) + " s";
    feed.SetState(FeedState::kDisconnected, detail);
    if (ShouldLog(failures)) feed.log().warn("{}: {}", feed.name(), detail);
    if (!SleepFor(stop, wait_s)) break;
  }
}

void RunSbs(const std::stop_token& stop, Feed feed, const SbsFeedOptions& o) {
  SbsStream stream(feed);
  RunTcp(stop, feed, o, stream);
}

void RunModeS(const std::stop_token& stop, Feed feed, const ModeSFeedOptions& o, bool beast,
              const std::optional<geo::Geodetic>& reference) {
  ModeSStream stream(feed, beast, o, reference);
  RunTcp(stop, feed, o, stream);
}

// A datagram feed's socket: bound once (a port in use is the feed's FAILED
// state), then every datagram to `take` with its receive time.
template <typename Take>
void RunUdp(const std::stop_token& stop, Feed& feed, const UdpFeedOptions& o, Take&& take) {
  Result<net::UdpSocket> socket = net::UdpSocket::Listen(o.host, o.port);
  if (!socket) {
    feed.SetState(FeedState::kFailed, socket.error().message);
    feed.log().error("{}: {}", feed.name(), socket.error().message);
    return;
  }
  const std::string listening = "listening on udp " + o.host + ":" + std::to_string(o.port);
  feed.SetState(FeedState::kConnected, listening);
  feed.log().info("{}: {}", feed.name(), listening);
  std::vector<std::uint8_t> buffer(65536);
  while (!stop.stop_requested()) {
    Result<std::size_t> n = socket.value().Receive(buffer, kReceivePoll);
    if (!n || n.value() == 0) continue;
    take(std::span<const std::uint8_t>(buffer.data(), n.value()), WallClockNowNs());
  }
}

void RunGdl90(const std::stop_token& stop, Feed feed, const UdpFeedOptions& o) {
  feeds::Gdl90Decoder decoder(
      [&feed](const feeds::AircraftReport& r) { feed.Report(r); },
      feed.Refusals<feeds::Gdl90Error>("frame refused", feeds::Gdl90RejectName));
  RunUdp(stop, feed, o, [&](std::span<const std::uint8_t> datagram, StampNs now) {
    decoder.Feed(datagram, now);
    feed.Update([&](FeedStatus& s) {
      const feeds::Gdl90Counters& c = decoder.counters();
      s.frames = c.frames;
      s.frame_reports = c.reports;
      CopyRefusals(c.rejected, feeds::Gdl90RejectName, "gdl90_", s.frame_refused);
    });
  });
}

// ASTERIX datagrams: CAT048 and CAT021 records become plots through
// AsterixToPlot; CAT034 service messages give each radar's scan timing.
class AsterixFeed {
 public:
  AsterixFeed(Feed& feed, const AsterixFeedOptions& o, const FeedOptions& feeds)
      : feed_(feed),
        convert_(o, feeds),
        decoder_(
            {.plot = [this](const feeds::AsterixPlot& r) { Take(convert_.Radar(r), "plots"); },
             .service = [this](const feeds::AsterixServiceMessage& m) { Service(m); },
             .adsb = [this](const feeds::AsterixAdsbReport& r) { Take(convert_.Adsb(r), "adsb"); },
             .system_track = [this](const feeds::AsterixSystemTrack& t) { System(t); },
             .reject = feed.Refusals<feeds::AsterixError>("refused", feeds::AsterixRejectName)}) {}

  void Take(std::span<const std::uint8_t> datagram, StampNs now) {
    decoder_.Feed(datagram, now);
    feed_.Update([&](FeedStatus& s) {
      const feeds::AsterixCounters& c = decoder_.counters();
      s.frames = c.records;
      s.frame_reports = c.plots + c.adsb_reports + c.system_tracks;
      CopyRefusals(c.rejected, feeds::AsterixRejectName, "asterix_", s.frame_refused);
      for (const auto& [key, n] : counters_) s.counters[key] = n;
    });
  }

 private:
  void Count(const AsterixSensorOptions* sensor, const std::string& what) {
    ++counters_[sensor != nullptr ? "sensor." + sensor->name + "." + what : what];
  }
  void Take(AsterixOutcome outcome, const char* kind) {
    if (!outcome.plot) {
      Count(outcome.sensor, outcome.dropped);
      if (ShouldLog(++dropped_)) {
        feed_.log().warn("{}: record dropped: {}", feed_.name(), outcome.dropped);
      }
      return;
    }
    Count(outcome.sensor, kind);
    feed_.Plot(std::move(*outcome.plot));
  }
  // North markers count the radar's scans; the time between two is its
  // measured scan period (I034/041, when sent, is the nominal one).
  void Service(const feeds::AsterixServiceMessage& m) {
    const AsterixSensorOptions* sensor = convert_.Sensor(m.sac, m.sic);
    if (sensor == nullptr) {
      Count(nullptr, "unknown_source");
      return;
    }
    const std::string prefix = "sensor." + sensor->name + ".";
    if (m.type == static_cast<std::uint8_t>(feeds::AsterixServiceType::kNorthMarker)) {
      ++counters_[prefix + "north_markers"];
      if (m.time_of_day_s) {
        double& last = last_north_s_[sensor->name];
        if (last > 0.0 && *m.time_of_day_s > last) {
          counters_[prefix + "scan_period_ms"] = std::llround((*m.time_of_day_s - last) * 1000.0);
        }
        last = *m.time_of_day_s;
      }
    } else if (m.type == static_cast<std::uint8_t>(feeds::AsterixServiceType::kSectorCrossing)) {
      ++counters_[prefix + "sector_crossings"];
    } else {
      ++counters_[prefix + "service_other"];
    }
    if (m.rotation_period_s) {
      counters_[prefix + "rotation_period_ms"] = std::llround(*m.rotation_period_s * 1000.0);
    }
  }
  // System tracks are another tracker's output: not plots, but tracks to
  // fuse with ours (tracking/system_tracks.hpp).
  void System(const feeds::AsterixSystemTrack& r) {
    std::string dropped;
    std::optional<tracking::SystemTrack> t = convert_.System(r, dropped);
    if (!t) {
      Count(convert_.Sensor(r.sac, r.sic), dropped);
      return;
    }
    Count(convert_.Sensor(r.sac, r.sic), "system_tracks");
    feed_.SystemTrack(std::move(*t));
  }

  Feed& feed_;
  AsterixToPlot convert_;
  feeds::AsterixDecoder decoder_;
  std::map<std::string, std::int64_t> counters_;
  std::map<std::string, double> last_north_s_;
  std::int64_t dropped_ = 0;
};

void RunAsterix(const std::stop_token& stop, Feed feed, const AsterixFeedOptions& o,
                const FeedOptions& feeds) {
  AsterixFeed asterix(feed, o, feeds);
  RunUdp(stop, feed, o.udp,
         [&](std::span<const std::uint8_t> datagram, StampNs now) { asterix.Take(datagram, now); });
}

// Remote ID datagrams (wellclear's framing) → drones → plots.
void RunRemoteId(const std::stop_token& stop, Feed feed, const UdpFeedOptions& o,
                 const FeedOptions& options) {
  const RemoteIdToPlot convert(options);
  feeds::RemoteIdDecoder decoder(
      [&](const feeds::RemoteIdReport& r) {
        if (std::optional<tracking::Plot> plot = convert(r, feed.name())) {
          feed.Plot(std::move(*plot));
        } else {
          feed.Update([](FeedStatus& s) { ++s.outside_layer; });
        }
      },
      feed.Refusals<feeds::RemoteIdError>("refused", feeds::RemoteIdRejectName));
  RunUdp(stop, feed, o, [&](std::span<const std::uint8_t> datagram, StampNs now) {
    decoder.Feed(datagram, now);
    decoder.Expire(now - kForgetAircraftNs);
    feed.Update([&](FeedStatus& s) {
      const feeds::RemoteIdCounters& c = decoder.counters();
      s.frames = c.messages;
      s.frame_reports = c.reports;
      CopyRefusals(c.rejected, feeds::RemoteIdRejectName, "remote_id_", s.frame_refused);
      s.counters["drones"] = static_cast<std::int64_t>(decoder.drone_count());
      s.counters["basic_ids"] = c.basic_ids;
      s.counters["systems"] = c.systems;
    });
  });
}

// "http://host:port/path" → {"http://host:port", "/path"}.
std::pair<std::string, std::string> SplitUrl(const std::string& url) {
  const std::size_t scheme = url.find("://");
  const std::size_t path = url.find('/', scheme == std::string::npos ? 0 : scheme + 3);
  if (path == std::string::npos) return {url, "/"};
  return {url.substr(0, path), url.substr(path)};
}

// The aircraft.json document of a feed: over HTTP, or the file a decoder
// writes (dump1090-mutability writes it every second, by rename, so a read
// never sees half a file).
class JsonSource {
 public:
  explicit JsonSource(const JsonFeedOptions& o) : o_(o) {
    if (o.url.empty()) return;
    const auto [base, path] = SplitUrl(o.url);
    path_ = path;
    client_.emplace(base);
    client_->set_connection_timeout(kConnectTimeout);
    client_->set_read_timeout(kConnectTimeout);
  }
  /// The document, or what went wrong getting it.
  Result<std::string> Get() {
    if (!client_) return config::ReadTextFile(o_.file);
    const httplib::Result response = client_->Get(path_);
    if (!response) return Error{o_.url + ": " + httplib::to_string(response.error())};
    if (response->status != 200)
      return Error{o_.url + ": HTTP status " + std::to_string(response->status)};
    return response->body;
  }

 private:
  const JsonFeedOptions& o_;
  std::string path_;
  std::optional<httplib::Client> client_;
};

void RunJson(const std::stop_token& stop, Feed feed, const JsonFeedOptions& o) {
  JsonSource source(o);
  std::map<std::string, StampNs> last_position;  // per ICAO: skip repeated positions
  std::int64_t failures = 0, refused = 0;
  // Aircraft entries refused, by reason, logged as every decoder's refusals.
  std::array<std::int64_t, feeds::kSbsRejectCount> refused_aircraft{};
  const auto log_refused = feed.Refusals<feeds::SbsError>("aircraft refused", feeds::SbsRejectName);
  while (!stop.stop_requested()) {
    const Result<std::string> body = source.Get();
    std::string problem;
    if (!body) {
      problem = body.error().message;
    } else if (Result<feeds::AircraftJson> doc = feeds::ParseAircraftJson(body.value()); !doc) {
      feed.Update([](FeedStatus& s) { ++s.refused_whole; });
      if (ShouldLog(++refused))
        feed.log().warn("{}: document refused: {}", feed.name(), doc.error().message);
      feed.SetState(FeedState::kConnected, "last document refused: " + doc.error().message);
    } else {
      feed.SetState(FeedState::kConnected);
      feed.Update([&](FeedStatus& s) {
        s.json_schema = feeds::JsonSchemaName(doc.value().schema);
        for (const auto& [field, n] : doc.value().unusable) s.unusable[field] += n;
      });
      failures = 0;
      for (const feeds::SbsError& e : doc.value().refused) {
        const std::int64_t n = ++refused_aircraft[static_cast<std::size_t>(e.reason)];
        feed.Update([&](FeedStatus& s) {
          ++s.aircraft_refused;
          s.aircraft_refused_by[feeds::SbsRejectName(e.reason)] = n;
        });
        log_refused(e, n);
      }
      for (const feeds::AircraftReport& r : doc.value().reports) {
        StampNs& last = last_position[r.icao];
        if (r.position_ns <= last) continue;
        last = r.position_ns;
        feed.Report(r);
      }
      std::erase_if(last_position, [&](const auto& kv) {
        return kv.second < doc.value().now_ns - kForgetAircraftNs;
      });
    }
    if (!problem.empty()) {
      feed.SetState(FeedState::kDisconnected, problem);
      if (ShouldLog(++failures)) feed.log().warn("{}: {}", feed.name(), problem);
    }
    if (!SleepFor(stop, o.period_s)) break;
  }
}

void RunCapture(const std::stop_token& stop, Feed feed, const CaptureFeedOptions& o) {
  Result<std::string> text = config::ReadTextFile(o.file);
  if (!text) {
    feed.SetState(FeedState::kFailed, text.error().message);
    feed.log().error("{}: {}", feed.name(), text.error().message);
    return;
  }
  std::vector<feeds::CaptureLine> lines;
  std::string_view rest = text.value();
  for (std::size_t number = 1; !rest.empty(); ++number) {
    const std::size_t end = rest.find('\n');
    const std::string_view line = rest.substr(0, end);
    rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
    Result<std::optional<feeds::CaptureLine>> parsed = feeds::ParseCaptureLine(line);
    if (!parsed) {
      feed.Update([](FeedStatus& s) { ++s.refused_whole; });
      feed.log().warn("{}:{}: {}", o.file, number, parsed.error().message);
    } else if (parsed.value()) {
      lines.push_back(*parsed.value());
    }
  }
  feeds::SbsDecoder decoder = feed.Decoder();
  feed.SetState(FeedState::kConnected, "playing " + std::to_string(lines.size()) + " lines at " +
                                           FormatNumber(o.speed) + "x");
  do {
    if (lines.empty()) break;
    const StampNs start = MonotonicNowNs();
    for (const feeds::CaptureLine& line : lines) {
      const StampNs due =
          feeds::CaptureDueNs(line.receive_ns, lines.front().receive_ns, start, o.speed);
      if (const StampNs wait = due - MonotonicNowNs();
          wait > 0 && !SleepFor(stop, NsToSeconds(wait)))
        return;
      decoder.FeedLine(line.sbs, WallClockNowNs());
      feed.Counters(decoder.counters());
    }
  } while (o.loop && !stop.stop_requested());
  feed.SetState(FeedState::kFinished, "played " + std::to_string(lines.size()) + " lines");
  feed.log().info("{}: capture finished", feed.name());
}

}  // namespace

FeedSources::FeedSources(const FeedOptions& options, std::shared_ptr<spdlog::logger> logger,
                         std::function<void()> on_plots)
    : shared_(std::make_shared<FeedSourcesState>(options, std::move(logger))) {
  shared_->on_plots = std::move(on_plots);
  // Entries first (the threads index them), then the threads.
  std::vector<Feed> feeds;
  for (const auto& o : options.sbs) feeds.push_back(shared_->Add(o.name));
  for (const auto& o : options.beast) feeds.push_back(shared_->Add(o.name));
  for (const auto& o : options.raw) feeds.push_back(shared_->Add(o.name));
  for (const auto& o : options.gdl90) feeds.push_back(shared_->Add(o.name));
  for (const auto& o : options.asterix) feeds.push_back(shared_->Add(o.udp.name));
  for (const auto& o : options.remote_id) feeds.push_back(shared_->Add(o.name));
  for (const auto& o : options.json) feeds.push_back(shared_->Add(o.name));
  for (const auto& o : options.capture) feeds.push_back(shared_->Add(o.name));
  std::size_t i = 0;
  for (const auto& o : options.sbs)
    shared_->threads.emplace_back(
        [f = feeds[i++], o](const std::stop_token& s) { RunSbs(s, f, o); });
  // Mode S local decoding against the receiver, else the origin.
  const geo::Geodetic reference = options.receiver.value_or(options.origin);
  for (const auto& o : options.beast) {
    shared_->threads.emplace_back([f = feeds[i++], o, reference](const std::stop_token& s) {
      RunModeS(s, f, o, true, reference);
    });
  }
  for (const auto& o : options.raw) {
    shared_->threads.emplace_back([f = feeds[i++], o, reference](const std::stop_token& s) {
      RunModeS(s, f, o, false, reference);
    });
  }
  for (const auto& o : options.gdl90) {
    shared_->threads.emplace_back(
        [f = feeds[i++], o](const std::stop_token& s) { RunGdl90(s, f, o); });
  }
  for (const auto& o : options.asterix) {
    shared_->threads.emplace_back(
        [f = feeds[i++], o, options](const std::stop_token& s) { RunAsterix(s, f, o, options); });
  }
  for (const auto& o : options.remote_id) {
    shared_->threads.emplace_back(
        [f = feeds[i++], o, options](const std::stop_token& s) { RunRemoteId(s, f, o, options); });
  }
  for (const auto& o : options.json)
    shared_->threads.emplace_back(
        [f = feeds[i++], o](const std::stop_token& s) { RunJson(s, f, o); });
  for (const auto& o : options.capture) {
    shared_->threads.emplace_back(
        [f = feeds[i++], o](const std::stop_token& s) { RunCapture(s, f, o); });
  }
}

FeedSources::~FeedSources() {
  for (std::jthread& t : shared_->threads) t.request_stop();
  shared_->threads.clear();  // joins
}

std::vector<tracking::Plot> FeedSources::TakePlots() {
  std::lock_guard lock(shared_->mutex);
  return std::exchange(shared_->plots, {});
}

std::vector<tracking::SystemTrack> FeedSources::TakeSystemTracks() {
  std::lock_guard lock(shared_->mutex);
  return std::exchange(shared_->system_tracks, {});
}

std::vector<FeedStatus> FeedSources::Status() const {
  std::lock_guard lock(shared_->mutex);
  return shared_->status;
}

}  // namespace wellclear::surveillance
