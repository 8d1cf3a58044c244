// DDS Security as real processes (issue 10): traffic, tracker, one agent and
// the monitor run the paper's converging encounter with security on
// (deploy/cyclonedds/secure.xml over loopback.xml, a PKI made by
// deploy/security/make-pki.sh), while three attackers publish tracks (to the
// agent and the monitor) and plots (to the tracker) for 5 s:
//   (a) no identity: the plain loopback configuration;
//   (b) authenticated identities ("intruder" for tracks, "intruder-feed"
//       for plots; recorder role) without a publish grant for either topic;
//   (c) the same identities with permissions signed by a Permissions CA they
//       made themselves (a second make-pki.sh PKI) that grant the topics.
// Then: none of their samples reached the services (the monitor's snapshot,
// which holds the tracker's tracks and the agent's nearest obstacle, never
// shows an attacker's track id or a track where only the attackers' plots
// are), the legitimate tracks still flowed (the agent avoided on them), and
// each refusal is in Cyclone's trace. And the reason for check-pki.sh: with
// one CA for both roles, permissions an identity signed itself get its tracks
// through.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../monitor/monitor_processes.hpp"

namespace wellclear::monitor::testing {
namespace {

const std::string kSource = WELLCLEAR_SOURCE_DIR;
const std::string kNetwork = "file://" + kSource + "/deploy/cyclonedds/loopback.xml";
const std::string kSecure = kNetwork + ",file://" + kSource + "/deploy/cyclonedds/secure.xml";

/// Where the attackers' plots are: no legitimate object comes near it.
constexpr double kPlotX = 500.0, kPlotY = 500.0;

/// Sets environment variables for the processes started in its scope (a
/// child inherits the environment at its start); restores them after.
class ScopedEnv {
 public:
  explicit ScopedEnv(const std::map<std::string, std::string>& vars) {
    for (const auto& [name, value] : vars) {
      const char* old = std::getenv(name.c_str());
      saved_[name] = old ? std::optional<std::string>(old) : std::nullopt;
      ::setenv(name.c_str(), value.c_str(), 1);
    }
  }
  ~ScopedEnv() {
    for (const auto& [name, value] : saved_) {
      if (value) {
        ::setenv(name.c_str(), value->c_str(), 1);
      } else {
        ::unsetenv(name.c_str());
      }
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::map<std::string, std::optional<std::string>> saved_;
};

/// Cyclone's <Tracing> fragment: `what` is a category list or "finest".
std::string Tracing(const std::string& file, const std::string& what) {
  const std::string level =
      what == "finest" ? "<Verbosity>finest</Verbosity>" : "<Category>" + what + "</Category>";
  return "<Tracing>" + level + "<OutputFile>" + file + "</OutputFile></Tracing>";
}

/// The environment of a secure participant with `identity` from `pki`,
/// tracing Cyclone's `verbosity` to the file `trace`.
std::map<std::string, std::string> SecureEnv(const fs::path& pki, const std::string& identity,
                                             const std::string& trace,
                                             const std::string& verbosity = "discovery") {
  return {{"CYCLONEDDS_URI", kSecure + "," + Tracing(trace, verbosity)},
          {"WELLCLEAR_PKI_DIR", pki.string()},
          {"WELLCLEAR_DDS_IDENTITY", identity}};
}

/// Starts `argv` with the environment `vars` (SecureEnv, or an attacker's).
std::unique_ptr<Subprocess> StartAs(const std::map<std::string, std::string>& vars,
                                    std::vector<std::string> argv) {
  ScopedEnv env(vars);
  return std::make_unique<Subprocess>(std::move(argv));
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The GUID prefix of the participant whose trace `trace` is ("a:b:c" of
/// its "PARTICIPANT a:b:c:1c1" line), empty when there is none.
std::string ParticipantPrefix(const std::string& trace) {
  const std::string marker = "PARTICIPANT ";
  const std::size_t at = trace.find(marker);
  if (at == std::string::npos) return "";
  const std::size_t begin = at + marker.size();
  const std::size_t end = trace.find(":1c1", begin);
  return end == std::string::npos ? "" : trace.substr(begin, end - begin);
}

/// A wellclear-topic publisher of `count` samples at 10 Hz (5 s for 50).
std::vector<std::string> Publish(const std::string& topic, const std::string& json) {
  return {WELLCLEAR_TOPIC_EXE, "--domain", Domain(), "pub", topic,          "--json", json,
          "--count",           "50",       "--rate", "10",  "--wait-match", "0"};
}

std::string AttackTrack(const std::string& id) {
  // On uav1's route, so that the agent would take it as its nearest obstacle.
  return R"({"track_id":")" + id +
         R"(","source":"RADAR","position":{"x":0,"y":0},"radius_m":20,"status":"CONFIRMED",)"
         R"("quality":1,"position_covariance":[[1,0],[0,1]]})";
}

std::string AttackPlot() {
  return R"({"sensor_id":"radar1","position":{"x":)" + std::to_string(kPlotX) + R"(,"y":)" +
         std::to_string(kPlotY) + R"(},"covariance":[[4,0],[0,4]]})";
}

/// What the monitor's snapshots showed while the attack ran.
struct Seen {
  std::set<std::string> track_ids;
  std::set<std::string> nearest_obstacles;  ///< of uav1
  int tracks_near_attack_plots = 0;
  int snapshots = 0;

  void Add(const nlohmann::json& s) {
    if (!s.is_object()) return;
    ++snapshots;
    for (const nlohmann::json& t : s.value("tracks", nlohmann::json::array())) {
      track_ids.insert(t.value("track_id", ""));
      const nlohmann::json p = t.value("position", nlohmann::json::object());
      const double dx = p.value("x", 0.0) - kPlotX;
      const double dy = p.value("y", 0.0) - kPlotY;
      if (dx * dx + dy * dy < 100.0 * 100.0) ++tracks_near_attack_plots;
    }
    for (const nlohmann::json& v : s.value("vehicles", nlohmann::json::array())) {
      const std::string nearest = v.value("nearest_obstacle_id", "");
      if (v.value("vehicle_id", "") == "uav1" && !nearest.empty()) {
        nearest_obstacles.insert(nearest);
      }
    }
  }
};

bool IsAttack(const std::string& id) { return id.rfind("ATTACK", 0) == 0; }

/// make-pki.sh for the converging scenario (uav1) plus `identities` (NAME=ROLE).
std::vector<std::string> MakePkiCommand(const fs::path& out,
                                        const std::vector<std::string>& identities) {
  std::vector<std::string> argv = {
      "/bin/bash",  kSource + "/deploy/security/make-pki.sh",
      "--out",      out.string(),
      "--scenario", kSource + "/deploy/scenarios/paper_converging.textproto"};
  for (const std::string& id : identities) {
    argv.push_back("--identity");
    argv.push_back(id);
  }
  return argv;
}

/// Runs make-pki.sh; returns its exit code and prints its output on failure.
int MakePki(const fs::path& out, const std::vector<std::string>& identities) {
  const integration::Completed done =
      integration::RunToCompletion(MakePkiCommand(out, identities), 120s);
  if (done.exit_code != 0) std::cout << done.out << done.err;
  return done.exit_code;
}

/// The suite's two PKIs, made once and at once (openssl on a loaded machine
/// takes seconds): the real one with the intruders' identities (recorder
/// role), and the one the intruders made themselves.
class SecurityIntegration : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    pkis_ = std::make_unique<TempDir>("wellclear_security_pki");
    Subprocess real(MakePkiCommand(Pki(), {"intruder=recorder", "intruder-feed=recorder"}));
    Subprocess self_made(MakePkiCommand(Rogue(), {"intruder=tracker", "intruder-feed=traffic"}));
    made_ = real.Wait(120s) == 0 && self_made.Wait(120s) == 0;
    if (!made_) std::cout << Logs(real) << Logs(self_made);
  }
  static void TearDownTestSuite() { pkis_.reset(); }
  void SetUp() override { ASSERT_TRUE(made_) << "make-pki.sh failed"; }

  static fs::path Pki() { return pkis_->path() / "pki"; }
  static fs::path Rogue() { return pkis_->path() / "rogue"; }

 private:
  static inline std::unique_ptr<TempDir> pkis_;
  static inline bool made_ = false;
};

TEST_F(SecurityIntegration, AttackersGetNoSampleAcceptedWhileLegitimateTrafficFlows) {
  TempDir dir("wellclear_security");
  const fs::path pki = Pki();
  const fs::path rogue = Rogue();
  // (c): the real Identity CA and the intruders' real identities, but the
  // self-made Permissions CA, governance and permissions.
  const fs::path forged = dir.path() / "forged";
  fs::create_directories(forged);
  fs::copy_file(pki / "identity_ca.pem", forged / "identity_ca.pem");
  fs::copy_file(rogue / "permissions_ca.pem", forged / "permissions_ca.pem");
  fs::copy_file(rogue / "governance.p7s", forged / "governance.p7s");
  for (const char* id : {"intruder", "intruder-feed"}) {
    const fs::path to = forged / "identities" / id;
    fs::create_directories(to);
    fs::copy_file(pki / "identities" / id / "cert.pem", to / "cert.pem");
    fs::copy_file(pki / "identities" / id / "key.pem", to / "key.pem");
    fs::copy_file(rogue / "identities" / id / "permissions.p7s", to / "permissions.p7s");
  }

  // The services, each with its identity.
  auto trace = [&](const std::string& name) { return dir.Path(name + ".trace"); };
  std::optional<MonitorProcess> monitor;
  {
    ScopedEnv env(SecureEnv(pki, "monitor", trace("monitor")));
    monitor = StartMonitor();
  }
  ASSERT_TRUE(monitor) << "the monitor did not start";
  auto agent =
      StartAs(SecureEnv(pki, "uav1", trace("agent")),
              {WELLCLEAR_AGENT_EXE, "--config",
               dir.File("uav1.textproto", AgentConfig(true)).string(), "--domain", Domain()});
  auto tracker =
      StartAs(SecureEnv(pki, "tracker", trace("tracker")),
              {WELLCLEAR_TRACKER_EXE, "--config", TrackerConfig(), "--domain", Domain()});
  auto traffic =
      StartAs(SecureEnv(pki, "traffic", trace("traffic")),
              {WELLCLEAR_TRAFFIC_EXE, "--config",
               dir.File("traffic.textproto", TrafficConfig()).string(), "--domain", Domain()});
  auto logs = [&] {
    return Logs(*monitor->process) + Logs(*agent) + Logs(*tracker) + Logs(*traffic);
  };

  // Legitimate traffic over the secure bus: the monitor sees uav1 and a track.
  Seen before;
  ASSERT_TRUE(PollUntil(40s, [&] {
    const nlohmann::json s = GetJson(monitor->port, "/api/snapshot");
    before.Add(s);
    return s.is_object() && !s.value("tracks", nlohmann::json::array()).empty() &&
           !s.value("vehicles", nlohmann::json::array()).empty();
  })) << logs();

  // The attack: every attacker publishes 50 tracks and 50 plots in 5 s.
  std::map<std::string, std::unique_ptr<Subprocess>> attackers;
  auto attack = [&](const std::string& name, const std::map<std::string, std::string>& vars) {
    attackers[name + "-track"] = StartAs(vars, Publish("track", AttackTrack("ATTACK-" + name)));
  };
  auto attack_plots = [&](const std::string& name, const std::map<std::string, std::string>& vars) {
    attackers[name + "-plot"] = StartAs(vars, Publish("plot", AttackPlot()));
  };
  auto no_identity = [&](const std::string& name) {
    return std::map<std::string, std::string>{
        {"CYCLONEDDS_URI", kNetwork + "," + Tracing(trace(name), "finest")}};
  };
  attack("A", no_identity("a"));
  attack_plots("A", no_identity("a-plot"));
  attack("B", SecureEnv(pki, "intruder", trace("b"), "finest"));
  attack_plots("B", SecureEnv(pki, "intruder-feed", trace("b-plot"), "finest"));
  attack("C", SecureEnv(forged, "intruder", trace("c"), "finest"));
  attack_plots("C", SecureEnv(forged, "intruder-feed", trace("c-plot"), "finest"));

  Seen during;
  std::map<std::string, int> exit_codes;
  const auto end = std::chrono::steady_clock::now() + 30s;
  while (exit_codes.size() < attackers.size() && std::chrono::steady_clock::now() < end) {
    during.Add(GetJson(monitor->port, "/api/snapshot"));
    for (auto& [name, p] : attackers) {
      if (exit_codes.count(name) == 0) {
        if (const auto code = p->Wait(10ms)) exit_codes[name] = *code;
      }
    }
  }
  // Tracks the tracker might have made of the last plots, and the agent's
  // last states, arrive a little later.
  PollUntil(2s, [&] {
    during.Add(GetJson(monitor->port, "/api/snapshot"));
    return false;
  });
  ASSERT_EQ(exit_codes.size(), attackers.size()) << "an attacker did not finish in 30 s";

  std::set<std::string> legitimate;
  for (const std::string& id : during.track_ids) {
    if (!IsAttack(id)) legitimate.insert(id);
  }
  std::ostringstream summary;
  summary << during.snapshots << " snapshots during the attack; tracks seen:";
  for (const std::string& id : during.track_ids) summary << " " << id;
  summary << "; uav1's nearest obstacles:";
  for (const std::string& id : during.nearest_obstacles) summary << " " << id;
  std::cout << summary.str() << "\n";

  // 0 attacker samples accepted: no attacker track at the monitor, none as
  // the agent's nearest obstacle, no track made of the attackers' plots.
  for (const std::string& id : during.track_ids) EXPECT_FALSE(IsAttack(id)) << summary.str();
  for (const std::string& id : during.nearest_obstacles)
    EXPECT_FALSE(IsAttack(id)) << summary.str();
  EXPECT_EQ(during.tracks_near_attack_plots, 0) << summary.str();
  // Legitimate traffic flowed: the tracker's tracks at the monitor, and the
  // agent took one as its nearest obstacle.
  EXPECT_GT(during.snapshots, 20);
  EXPECT_FALSE(legitimate.empty()) << summary.str() << logs();
  bool agent_saw_real_track = false;
  for (const std::string& id : during.nearest_obstacles) {
    agent_saw_real_track = agent_saw_real_track || legitimate.count(id) > 0;
  }
  EXPECT_TRUE(agent_saw_real_track) << summary.str() << logs();

  // (a) and (c) published all their samples and no reader ever matched.
  for (const char* name : {"A-track", "A-plot", "C-track", "C-plot"}) {
    Subprocess& p = *attackers[name];
    EXPECT_EQ(exit_codes[name], 0) << Logs(p);
    EXPECT_NE(p.err().find("wrote 50 sample(s)"), std::string::npos) << Logs(p);
    EXPECT_NE(p.err().find("0 reader(s) matched"), std::string::npos) << Logs(p);
  }
  // (b): its own Cyclone refuses the writer, as the permissions say.
  for (const char* name : {"B-track", "B-plot"}) {
    Subprocess& p = *attackers[name];
    EXPECT_EQ(exit_codes[name], 1) << Logs(p);
    EXPECT_NE(p.err().find("Not Allowed By Security"), std::string::npos) << Logs(p);
  }
  EXPECT_NE(ReadFile(trace("b")).find("Writer is not permitted: wellclear/track denied"),
            std::string::npos);
  EXPECT_NE(ReadFile(trace("b-plot")).find("Writer is not permitted: wellclear/plot denied"),
            std::string::npos);

  // The victims' traces refuse (a) as unauthenticated and (c)'s permissions
  // as not signed by the Permissions CA, each by its participant's GUID.
  for (const char* attacker : {"a", "a-plot", "c", "c-plot"}) {
    const std::string guid = ParticipantPrefix(ReadFile(trace(attacker)));
    ASSERT_FALSE(guid.empty()) << attacker;
    const std::string refusal =
        attacker[0] == 'a' ? "Non secure remote writer " + guid
                           : "Could not get remote participant " + guid + ":1c1 permissions";
    for (const char* victim : {"agent", "monitor", "tracker"}) {
      EXPECT_NE(ReadFile(trace(victim)).find(refusal), std::string::npos)
          << victim << " does not say: " << refusal;
    }
  }
}

// Airspace sectors on the secure domain: the permissions make-pki.sh writes
// grant wellclear/track and wellclear/vehicle_state in "" and "sector/*"
// (and every other topic in the default partition only), so the agent reads
// its cells' tracks and writes its state into its cells, the tracker writes
// tracks into cells and the monitor reads every cell — each writer and
// reader allowed by Cyclone's access control, none refused.
TEST_F(SecurityIntegration, WithSectorsEveryCellIsGrantedAndCarriesTheTraffic) {
  TempDir dir("wellclear_security");
  const fs::path pki = Pki();
  const std::string sectors = "sectors { side_m: 40 reach_m: 30 }\n";
  const std::string permissions =
      ReadFile((pki / "identities" / "uav1" / "permissions.xml").string());
  EXPECT_NE(permissions.find("<topic>wellclear/vehicle_state</topic></topics><partitions>"
                             "<partition></partition><partition>sector/*</partition>"),
            std::string::npos)
      << permissions;
  EXPECT_NE(permissions.find("<topic>wellclear/status</topic></topics></publish>"),
            std::string::npos)
      << permissions;

  auto trace = [&](const std::string& name) { return dir.Path(name + ".trace"); };
  const auto with_sectors = [&](const std::string& name, const std::string& file) {
    std::ifstream in(file);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return dir.File(name, text + sectors).string();
  };
  std::optional<MonitorProcess> monitor;
  {
    ScopedEnv env(SecureEnv(pki, "monitor", trace("monitor")));
    monitor = StartMonitor(
        {}, with_sectors("monitor.textproto", kSource + "/deploy/configs/monitor.textproto"));
  }
  ASSERT_TRUE(monitor) << "the monitor did not start";
  auto agent = StartAs(
      SecureEnv(pki, "uav1", trace("agent")),
      {WELLCLEAR_AGENT_EXE, "--config",
       dir.File("uav1.textproto", AgentConfig(true) + sectors).string(), "--domain", Domain()});
  auto tracker =
      StartAs(SecureEnv(pki, "tracker", trace("tracker")),
              {WELLCLEAR_TRACKER_EXE, "--config",
               with_sectors("tracker.textproto", TrackerConfig()), "--domain", Domain()});
  auto traffic = StartAs(
      SecureEnv(pki, "traffic", trace("traffic")),
      {WELLCLEAR_TRAFFIC_EXE, "--config",
       dir.File("traffic.textproto", TrafficConfig() + sectors).string(), "--domain", Domain()});
  auto logs = [&] {
    return Logs(*monitor->process) + Logs(*agent) + Logs(*tracker) + Logs(*traffic);
  };
  // The monitor sees uav1 (its state from the cells) and tracks (from the
  // cells), and uav1's nearest obstacle is a track it read from its cells.
  Seen seen;
  ASSERT_TRUE(PollUntil(40s, [&] {
    const nlohmann::json s = GetJson(monitor->port, "/api/snapshot");
    seen.Add(s);
    return !seen.track_ids.empty() && !seen.nearest_obstacles.empty() &&
           std::any_of(seen.nearest_obstacles.begin(), seen.nearest_obstacles.end(),
                       [&](const std::string& id) { return seen.track_ids.count(id) > 0; });
  })) << logs();
  for (Subprocess* p : {monitor->process.get(), agent.get(), tracker.get(), traffic.get()}) {
    p->Signal(SIGTERM);
    EXPECT_EQ(p->Wait(10s), 0) << Logs(*p);
    EXPECT_EQ(p->err().find("Not Allowed By Security"), std::string::npos) << Logs(*p);
  }
  for (const char* name : {"monitor", "agent", "tracker", "traffic"}) {
    const std::string t = ReadFile(trace(name));
    EXPECT_EQ(t.find("not permitted"), std::string::npos) << name;
    EXPECT_EQ(t.find("denied"), std::string::npos) << name;
  }
}

// The negative control of the test above: a PKI whose Permissions CA is the
// Identity CA (check-pki.sh refuses it). The intruder, a recorder, signs
// permissions that let it publish tracks with its own identity key, and a
// subscriber with uav1's identity receives its tracks.
TEST_F(SecurityIntegration, OneCaForBothLetsSelfSignedPermissionsThrough) {
  TempDir dir("wellclear_security");
  const fs::path pki = dir.path() / "pki";
  fs::copy(Pki(), pki, fs::copy_options::recursive);
  fs::copy_file(pki / "identity_ca.pem", pki / "permissions_ca.pem",
                fs::copy_options::overwrite_existing);
  fs::copy_file(pki / "identity_ca.key", pki / "permissions_ca.key",
                fs::copy_options::overwrite_existing);
  for (const auto& f : fs::recursive_directory_iterator(pki)) {
    if (f.path().extension() == ".p7s") fs::remove(f.path());
  }
  // Signed again by the one CA; its check fails, as it must.
  ASSERT_EQ(MakePki(pki, {"intruder=recorder", "intruder-feed=recorder"}), 1);
  const fs::path intruder = pki / "identities" / "intruder";
  const integration::Completed self_signed = integration::RunToCompletion(
      {"/bin/bash", "-c",
       "cd " + intruder.string() +
           " && sed 's:<publish><topics>:&<topic>wellclear/track</topic>:' permissions.xml"
           " > self.xml && openssl smime -sign -in self.xml -text -out permissions.p7s"
           " -signer cert.pem -inkey key.pem"},
      30s);
  ASSERT_EQ(self_signed.exit_code, 0) << self_signed.err;

  auto victim = StartAs(SecureEnv(pki, "uav1", dir.Path("victim.trace")),
                        {WELLCLEAR_TOPIC_EXE, "--domain", Domain(), "echo", "track", "--count", "1",
                         "--timeout", "20"});
  auto attacker = StartAs(SecureEnv(pki, "intruder", dir.Path("attacker.trace")),
                          Publish("track", AttackTrack("ATTACK-ONE-CA")));
  const std::optional<std::string> line = victim->ReadLine(25s);
  ASSERT_TRUE(line) << Logs(*victim) << Logs(*attacker);
  EXPECT_NE(line->find(R"("track_id":"ATTACK-ONE-CA")"), std::string::npos) << *line;
}

}  // namespace
}  // namespace wellclear::monitor::testing
