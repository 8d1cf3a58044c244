#include "gain_fit_app.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "wellclear/core/format.hpp"

namespace wellclear::sim_app {
namespace {

constexpr const char* kColumns[] = {"t", "cmd_vx", "cmd_vy", "vx", "vy"};

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(0, 1);
    cells.push_back(cell);
  }
  return cells;
}

Result<double> Number(const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value))
    return Error{"'" + text + "' is not a number"};
  return value;
}

std::string Fixed(double value, int decimals) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(decimals);
  out << value;
  return out.str();
}

avoidance::VelocitySample Sample(const double (&v)[5]) {
  return {v[0], Vec2(v[1], v[2]), Vec2(v[3], v[4])};
}

}  // namespace

Result<std::vector<avoidance::VelocitySample>> ReadVelocityLog(
    const std::string& path, const std::optional<std::string>& mode) {
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot be read"};
  std::vector<avoidance::VelocitySample> samples;
  std::map<std::string, std::size_t> column;  // CSV: name → index
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string where = path + ":" + std::to_string(number) + ": ";
    if (line.empty() || line == "\r") continue;
    double v[5] = {};
    if (line.front() == '{') {
      const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_discarded() || !j.is_object()) return Error{where + "not a JSON object"};
      if (mode && j.value("mode", "") != *mode) continue;
      for (int i = 0; i < 5; ++i) {
        if (!j.contains(kColumns[i]) || !j[kColumns[i]].is_number())
          return Error{where + "no number '" + kColumns[i] + "'"};
        v[i] = j[kColumns[i]].get<double>();
      }
    } else if (column.empty()) {
      const std::vector<std::string> names = SplitCsv(line);
      for (std::size_t i = 0; i < names.size(); ++i) column[names[i]] = i;
      for (const char* name : kColumns) {
        if (!column.count(name))
          return Error{where + "the header has no column '" + name +
                       "' (t, cmd_vx, cmd_vy, vx, vy)"};
      }
      if (mode && !column.count("mode")) return Error{where + "--mode needs a 'mode' column"};
      continue;
    } else {
      const std::vector<std::string> cells = SplitCsv(line);
      if (mode && (column["mode"] >= cells.size() || cells[column["mode"]] != *mode)) continue;
      for (int i = 0; i < 5; ++i) {
        const std::size_t at = column[kColumns[i]];
        if (at >= cells.size()) return Error{where + "no value for '" + kColumns[i] + "'"};
        Result<double> n = Number(cells[at]);
        if (!n) return Error{where + kColumns[i] + ": " + n.error().message};
        v[i] = n.value();
      }
    }
    if (!samples.empty() && v[0] <= samples.back().time_s)
      return Error{where + "t = " + FormatNumber(v[0]) + " does not increase"};
    samples.push_back(Sample(v));
  }
  return samples;
}

int GainFitCommand(const GainFitOptions& options, std::ostream& out, std::ostream& err) {
  Result<std::vector<avoidance::VelocitySample>> samples =
      ReadVelocityLog(options.log_path, options.mode);
  if (!samples) {
    err << "wellclear-sim fit-gain: " << samples.error().message << "\n";
    return 1;
  }
  Result<avoidance::GainFit> plain = avoidance::FitGain(samples.value());
  Result<avoidance::GainFit> delayed =
      avoidance::FitGainAndDelay(samples.value(), options.max_delay_ms / 1000.0);
  if (!plain || !delayed) {
    err << "wellclear-sim fit-gain: " << options.log_path << ": "
        << (plain ? delayed.error() : plain.error()).message << "\n";
    return 1;
  }
  const avoidance::GainFit& p = plain.value();
  const avoidance::GainFit& d = delayed.value();
  out << "fitted to " << p.pairs << " sample pairs of " << options.log_path << ":\n"
      << "  no delay:   l = " << Fixed(p.gain_l, 2) << " 1/s, RMS residual " << Fixed(p.rms_mps, 3)
      << " m/s\n"
      << "  with delay: l = " << Fixed(d.gain_l, 2) << " 1/s after " << Fixed(d.delay_s * 1000.0, 0)
      << " ms, RMS residual " << Fixed(d.rms_mps, 3) << " m/s\n"
      << "gain_l: " << Fixed(p.gain_l, 2)
      << "  # the agent's config: the law's model has no delay, so the no-delay fit\n";
  if (options.json_path) {
    nlohmann::ordered_json j = {
        {"log", options.log_path},
        {"pairs", p.pairs},
        {"gain_l", p.gain_l},
        {"rms_mps", p.rms_mps},
        {"with_delay", {{"gain_l", d.gain_l}, {"delay_s", d.delay_s}, {"rms_mps", d.rms_mps}}}};
    std::ofstream file(*options.json_path);
    file << j.dump(2) << "\n";
    if (!file) {
      err << "wellclear-sim fit-gain: " << *options.json_path << ": cannot be written\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace wellclear::sim_app
