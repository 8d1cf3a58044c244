#pragma once

// A line-by-line check of the Prometheus text exposition format (0.0.4):
// HELP/TYPE lines, sample grammar, label syntax, families contiguous and
// typed before their samples, counters ≥ 0, histogram buckets with
// increasing `le`, non-decreasing counts and +Inf equal to _count.
// Returns every problem found, "line N: ..." each; empty when the text is good.

#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace wellclear::monitor::testing {

/// One sample line, parsed.
struct PromSample {
  std::string name;
  std::map<std::string, std::string> labels;
  double value = 0.0;
};

inline std::optional<double> ParsePromValue(const std::string& text) {
  if (text == "NaN") return std::nan("");
  if (text == "+Inf" || text == "Inf") return HUGE_VAL;
  if (text == "-Inf") return -HUGE_VAL;
  static const std::regex kNumber(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
  if (!std::regex_match(text, kNumber)) return std::nullopt;
  return std::strtod(text.c_str(), nullptr);
}

/// Parses "name{a="x",b="y"} value [timestamp]"; nothing when malformed.
inline std::optional<PromSample> ParsePromSample(const std::string& line) {
  static const std::regex kName(R"(^([a-zA-Z_:][a-zA-Z0-9_:]*))");
  static const std::regex kLabel(R"(^([a-zA-Z_][a-zA-Z0-9_]*)="((?:[^"\\\n]|\\[\\"n])*)\")");
  PromSample s;
  std::smatch m;
  if (!std::regex_search(line, m, kName)) return std::nullopt;
  s.name = m[1];
  std::string rest = line.substr(s.name.size());
  if (!rest.empty() && rest[0] == '{') {
    rest = rest.substr(1);
    while (!rest.empty() && rest[0] != '}') {
      if (!std::regex_search(rest, m, kLabel)) return std::nullopt;
      if (!s.labels.emplace(m[1], m[2]).second) return std::nullopt;  // repeated label
      rest = rest.substr(static_cast<std::size_t>(m[0].length()));
      if (!rest.empty() && rest[0] == ',') rest = rest.substr(1);
    }
    if (rest.empty()) return std::nullopt;
    rest = rest.substr(1);  // '}'
  }
  static const std::regex kTail(R"(^ (\S+)( -?\d+)?$)");
  if (!std::regex_match(rest, m, kTail)) return std::nullopt;
  const std::optional<double> value = ParsePromValue(m[1]);
  if (!value) return std::nullopt;
  s.value = *value;
  return s;
}

/// The problems of `text` (empty: valid); `samples` receives every sample.
inline std::vector<std::string> CheckPrometheusText(const std::string& text,
                                                    std::vector<PromSample>* samples = nullptr) {
  std::vector<std::string> problems;
  if (text.empty() || text.back() != '\n') problems.push_back("text does not end with a newline");
  static const std::regex kHelp(R"(^# HELP ([a-zA-Z_:][a-zA-Z0-9_:]*) (.*)$)");
  static const std::regex kType(
      R"(^# TYPE ([a-zA-Z_:][a-zA-Z0-9_:]*) (counter|gauge|histogram|summary|untyped)$)");
  std::map<std::string, std::string> types;
  std::set<std::string> helps, finished;
  std::string current;  // family of the samples being read
  struct Buckets {
    std::vector<std::pair<double, double>> le_count;
    std::optional<double> count;
  };
  std::map<std::string, Buckets> histograms;  // by family and labels other than le

  auto family_of = [&](const std::string& name) {
    for (const char* suffix : {"_bucket", "_sum", "_count"}) {
      const std::string sfx(suffix);
      if (name.size() > sfx.size() &&
          name.compare(name.size() - sfx.size(), sfx.size(), sfx) == 0) {
        const std::string base = name.substr(0, name.size() - sfx.size());
        const auto t = types.find(base);
        if (t != types.end() && (t->second == "histogram" || t->second == "summary")) return base;
      }
    }
    return name;
  };

  std::size_t number = 0, begin = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    const std::string line = text.substr(begin, end == std::string::npos ? end : end - begin);
    begin = end == std::string::npos ? text.size() : end + 1;
    ++number;
    const std::string where = "line " + std::to_string(number) + ": ";
    std::smatch m;
    if (line.empty()) continue;
    if (line.rfind("# HELP ", 0) == 0) {
      if (!std::regex_match(line, m, kHelp)) {
        problems.push_back(where + "bad HELP line: " + line);
      } else if (!helps.insert(m[1]).second) {
        problems.push_back(where + "second HELP for " + std::string(m[1]));
      }
      continue;
    }
    if (line.rfind("# TYPE ", 0) == 0) {
      if (!std::regex_match(line, m, kType)) {
        problems.push_back(where + "bad TYPE line: " + line);
      } else if (types.count(m[1]) != 0) {
        problems.push_back(where + "second TYPE for " + std::string(m[1]));
      } else {
        types[m[1]] = m[2];
      }
      continue;
    }
    if (line[0] == '#') continue;  // a comment
    const std::optional<PromSample> s = ParsePromSample(line);
    if (!s) {
      problems.push_back(where + "not a sample: " + line);
      continue;
    }
    if (samples) samples->push_back(*s);
    const std::string family = family_of(s->name);
    if (types.count(family) == 0) problems.push_back(where + "sample before its TYPE: " + line);
    if (family != current) {
      if (finished.count(family) != 0)
        problems.push_back(where + "family " + family + " is not contiguous");
      if (!current.empty()) finished.insert(current);
      current = family;
    }
    const std::string type = types.count(family) ? types[family] : "";
    if (type == "counter" && !(s->value >= 0.0))
      problems.push_back(where + "counter below 0 or NaN: " + line);
    if (type == "histogram") {
      std::map<std::string, std::string> others = s->labels;
      others.erase("le");
      std::string key = family;
      for (const auto& [k, v] : others) key += "," + k + "=" + v;
      Buckets& b = histograms[key];
      if (s->name == family + "_bucket") {
        const auto le = s->labels.find("le");
        const std::optional<double> bound =
            le == s->labels.end() ? std::nullopt : ParsePromValue(le->second);
        if (!bound) {
          problems.push_back(where + "bucket without a numeric le: " + line);
        } else {
          if (!b.le_count.empty() && !(*bound > b.le_count.back().first))
            problems.push_back(where + "le not increasing: " + line);
          if (!b.le_count.empty() && s->value < b.le_count.back().second)
            problems.push_back(where + "bucket count decreasing: " + line);
          b.le_count.emplace_back(*bound, s->value);
        }
      } else if (s->name == family + "_count") {
        b.count = s->value;
      } else if (s->name != family + "_sum") {
        problems.push_back(where + "unexpected histogram sample: " + line);
      }
    }
  }
  for (const auto& [key, b] : histograms) {
    if (b.le_count.empty() || !std::isinf(b.le_count.back().first)) {
      problems.push_back(key + ": no +Inf bucket");
    } else if (!b.count || *b.count != b.le_count.back().second) {
      problems.push_back(key + ": +Inf bucket is not _count");
    }
  }
  return problems;
}

}  // namespace wellclear::monitor::testing
