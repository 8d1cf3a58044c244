#include "wellclear/bus/json.hpp"

#include <spdlog/fmt/fmt.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "wellclear/bus/fields.hpp"
#include "wellclear/bus/topics.hpp"

namespace wellclear::bus {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

// --- domain -> JSON ---------------------------------------------------------

ordered_json Dump(const std::string& v) { return v; }
ordered_json Dump(std::int64_t v) { return v; }
ordered_json Dump(std::uint32_t v) { return v; }
ordered_json Dump(double v) { return v; }
ordered_json Dump(bool v) { return v; }
ordered_json Dump(const Vec2& v) { return ordered_json{{"x", v.x()}, {"y", v.y()}}; }
ordered_json Dump(const Mat2& m) {
  return ordered_json::array({{m(0, 0), m(0, 1)}, {m(1, 0), m(1, 1)}});
}
template <NamedEnum E>
ordered_json Dump(E v) {
  if (IsKnown(v)) return std::string(EnumName(v));
  return static_cast<int>(v);
}
template <HasFields T>
ordered_json Dump(const T& message);
template <typename T>
ordered_json Dump(const std::vector<T>& v) {
  ordered_json out = ordered_json::array();
  for (const T& element : v) out.push_back(Dump(element));
  return out;
}
template <HasFields T>
ordered_json Dump(const T& message) {
  ordered_json out = ordered_json::object();
  ForEachField<T>(
      [&](const auto& field) { out[std::string(field.name)] = Dump(message.*field.domain); });
  return out;
}

// --- JSON -> domain ----------------------------------------------------------

/// Thrown inside this file only; FromJson turns it into an Error.
struct FieldError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string Describe(const json& j) {
  std::string text = j.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

[[noreturn]] void Expected(const std::string& path, const char* what, const json& j) {
  throw FieldError(path + ": expected " + what + ", got " + Describe(j));
}

void Load(const json& j, const std::string& path, std::string& out) {
  if (!j.is_string()) Expected(path, "a string", j);
  out = j.get<std::string>();
}

void Load(const json& j, const std::string& path, double& out) {
  if (j.is_number()) {
    out = j.get<double>();
    return;
  }
  if (j.is_string()) {
    const auto& s = j.get_ref<const std::string&>();
    if (s == "nan") {
      out = std::numeric_limits<double>::quiet_NaN();
      return;
    }
    if (s == "inf" || s == "-inf") {
      out = s == "inf" ? std::numeric_limits<double>::infinity()
                       : -std::numeric_limits<double>::infinity();
      return;
    }
  }
  Expected(path, "a number", j);
}

/// An integer in [lo, hi]; a float with an integral value (1e9) counts.
template <typename I>
void LoadInteger(const json& j, const std::string& path, I& out) {
  constexpr auto lo = std::numeric_limits<I>::min();
  constexpr auto hi = std::numeric_limits<I>::max();
  const std::string what = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (j.is_number_unsigned()) {
    const auto v = j.get<std::uint64_t>();
    if (v > static_cast<std::uint64_t>(hi)) Expected(path, what.c_str(), j);
    out = static_cast<I>(v);
  } else if (j.is_number_integer()) {
    const auto v = j.get<std::int64_t>();
    if (v < static_cast<std::int64_t>(lo) ||
        (v > 0 && static_cast<std::uint64_t>(v) > static_cast<std::uint64_t>(hi))) {
      Expected(path, what.c_str(), j);
    }
    out = static_cast<I>(v);
  } else if (j.is_number_float()) {
    const double v = j.get<double>();
    if (!(std::trunc(v) == v && v >= static_cast<double>(lo) && v <= static_cast<double>(hi))) {
      Expected(path, what.c_str(), j);
    }
    out = static_cast<I>(v);
  } else {
    Expected(path, what.c_str(), j);
  }
}
void Load(const json& j, const std::string& path, std::int64_t& out) { LoadInteger(j, path, out); }
void Load(const json& j, const std::string& path, std::uint32_t& out) { LoadInteger(j, path, out); }

void Load(const json& j, const std::string& path, bool& out) {
  if (!j.is_boolean()) Expected(path, "true or false", j);
  out = j.get<bool>();
}

/// Rejects members of `j` that are not in `allowed`.
template <std::size_t N>
void OnlyKnownKeys(const json& j, const std::string& path,
                   const std::array<std::string_view, N>& allowed) {
  for (const auto& item : j.items()) {
    bool known = false;
    for (std::string_view name : allowed) known = known || name == item.key();
    if (!known) {
      throw FieldError(fmt::format("{}: unknown field '{}' (fields: {})", path, item.key(),
                                   fmt::join(allowed, ", ")));
    }
  }
}

void Load(const json& j, const std::string& path, Vec2& out) {
  if (!j.is_object()) Expected(path, "an object {\"x\": .., \"y\": ..}", j);
  OnlyKnownKeys(j, path, std::array<std::string_view, 2>{"x", "y"});
  out = Vec2::Zero();
  if (j.contains("x")) Load(j.at("x"), path + ".x", out.x());
  if (j.contains("y")) Load(j.at("y"), path + ".y", out.y());
}

void Load(const json& j, const std::string& path, Mat2& out) {
  const char* what = "a 2x2 array [[xx, xy], [yx, yy]]";
  if (!j.is_array() || j.size() != 2) Expected(path, what, j);
  for (int r = 0; r < 2; ++r) {
    const json& row = j[static_cast<std::size_t>(r)];
    if (!row.is_array() || row.size() != 2) Expected(path, what, j);
    for (int c = 0; c < 2; ++c) {
      Load(row[static_cast<std::size_t>(c)],
           path + "[" + std::to_string(r) + "][" + std::to_string(c) + "]", out(r, c));
    }
  }
}

template <NamedEnum E>
void Load(const json& j, const std::string& path, E& out) {
  const auto& names = EnumNames<E>::kNames;
  if (j.is_string()) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == j.get_ref<const std::string&>()) {
        out = static_cast<E>(i);
        return;
      }
    }
  }
  std::string what = "one of";
  for (std::string_view name : names) what += " \"" + std::string(name) + "\"";
  Expected(path, what.c_str(), j);
}

template <HasFields T>
void Load(const json& j, const std::string& path, T& out);

template <typename T>
void Load(const json& j, const std::string& path, std::vector<T>& out) {
  if (!j.is_array()) Expected(path, "an array", j);
  out.assign(j.size(), T{});
  for (std::size_t i = 0; i < j.size(); ++i) {
    Load(j[i], path + "[" + std::to_string(i) + "]", out[i]);
  }
}

template <HasFields T>
std::array<std::string_view, std::tuple_size_v<decltype(Fields<T>::kAll)>> FieldNames() {
  std::array<std::string_view, std::tuple_size_v<decltype(Fields<T>::kAll)>> names{};
  std::size_t i = 0;
  ForEachField<T>([&](const auto& field) { names[i++] = field.name; });
  return names;
}

template <HasFields T>
void Load(const json& j, const std::string& path, T& out) {
  if (!j.is_object()) Expected(path, "an object", j);
  OnlyKnownKeys(j, path, FieldNames<T>());
  out = T{};
  ForEachField<T>([&](const auto& field) {
    const std::string name(field.name);
    if (j.contains(name)) Load(j.at(name), path + "." + name, out.*field.domain);
  });
}

}  // namespace

template <typename T>
nlohmann::ordered_json ToJson(const T& message) {
  return Dump(message);
}

template <typename T>
Result<T> FromJson(const nlohmann::json& object) {
  const std::string path(TopicTraits<T>::kShortName);
  if (!object.is_object()) return Error{path + ": expected a JSON object, got " + Describe(object)};
  T message;
  try {
    Load(object, path, message);
  } catch (const FieldError& e) {
    return Error{e.what()};
  }
  return message;
}

#define WELLCLEAR_BUS_JSON_INSTANTIATE(T)                      \
  template nlohmann::ordered_json ToJson<T>(const T& message); \
  template Result<T> FromJson<T>(const nlohmann::json& object);
WELLCLEAR_BUS_JSON_INSTANTIATE(VehicleState)
WELLCLEAR_BUS_JSON_INSTANTIATE(Mission)
WELLCLEAR_BUS_JSON_INSTANTIATE(Plot)
WELLCLEAR_BUS_JSON_INSTANTIATE(Track)
WELLCLEAR_BUS_JSON_INSTANTIATE(ConflictAlert)
WELLCLEAR_BUS_JSON_INSTANTIATE(TruthState)
WELLCLEAR_BUS_JSON_INSTANTIATE(ServiceStatus)
#undef WELLCLEAR_BUS_JSON_INSTANTIATE

}  // namespace wellclear::bus
