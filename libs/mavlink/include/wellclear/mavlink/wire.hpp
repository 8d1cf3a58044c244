#pragma once

// The wire layout of each message of messages.hpp: its fields in MAVLink
// serialisation order (https://mavlink.io/en/guide/serialization.html,
// "Field Reordering": non-extension fields sorted by the size of their base
// type, largest first, stable with respect to the XML order; extension
// fields after them in XML order, never reordered), little-endian.
//
// From the same list, at compile time: the payload lengths (without and with
// extensions) and CRC_EXTRA ("CRC_EXTRA Calculation": the checksum over
// "NAME " then "type name " for each non-extension field in wire order, plus
// the array length as one byte for an array; extra = low byte ^ high byte),
// which is checked against the XML-derived kCrcExtra of each message.

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <tuple>
#include <type_traits>

#include "wellclear/mavlink/crc.hpp"
#include "wellclear/mavlink/messages.hpp"

namespace wellclear::mavlink {

/// A field of message Msg of type T (a scalar or a std::array of scalars).
template <class Msg, class T>
struct Field {
  T Msg::*member;
  std::string_view name;
};
// Spelled out for compilers without aggregate deduction (clang < 17).
template <class Msg, class T>
Field(T Msg::*, std::string_view) -> Field<Msg, T>;

/// Specialised per message: `fields` in wire order, the first
/// `base_field_count` of them not extensions.
template <class Msg>
struct Wire;

template <>
struct Wire<Heartbeat> {
  using M = Heartbeat;
  static constexpr std::size_t base_field_count = 6;
  static constexpr auto fields =
      std::make_tuple(Field{&M::custom_mode, "custom_mode"}, Field{&M::type, "type"},
                      Field{&M::autopilot, "autopilot"}, Field{&M::base_mode, "base_mode"},
                      Field{&M::system_status, "system_status"},
                      // uint8_t_mavlink_version hashes as uint8_t (the generator's rule).
                      Field{&M::mavlink_version, "mavlink_version"});
};

template <>
struct Wire<SysStatus> {
  using M = SysStatus;
  static constexpr std::size_t base_field_count = 13;
  static constexpr auto fields = std::make_tuple(
      Field{&M::onboard_control_sensors_present, "onboard_control_sensors_present"},
      Field{&M::onboard_control_sensors_enabled, "onboard_control_sensors_enabled"},
      Field{&M::onboard_control_sensors_health, "onboard_control_sensors_health"},
      Field{&M::load, "load"}, Field{&M::voltage_battery, "voltage_battery"},
      Field{&M::current_battery, "current_battery"}, Field{&M::drop_rate_comm, "drop_rate_comm"},
      Field{&M::errors_comm, "errors_comm"}, Field{&M::errors_count1, "errors_count1"},
      Field{&M::errors_count2, "errors_count2"}, Field{&M::errors_count3, "errors_count3"},
      Field{&M::errors_count4, "errors_count4"}, Field{&M::battery_remaining, "battery_remaining"},
      Field{&M::onboard_control_sensors_present_extended,
            "onboard_control_sensors_present_extended"},
      Field{&M::onboard_control_sensors_enabled_extended,
            "onboard_control_sensors_enabled_extended"},
      Field{&M::onboard_control_sensors_health_extended,
            "onboard_control_sensors_health_extended"});
};

template <>
struct Wire<LocalPositionNed> {
  using M = LocalPositionNed;
  static constexpr std::size_t base_field_count = 7;
  static constexpr auto fields = std::make_tuple(
      Field{&M::time_boot_ms, "time_boot_ms"}, Field{&M::x, "x"}, Field{&M::y, "y"},
      Field{&M::z, "z"}, Field{&M::vx, "vx"}, Field{&M::vy, "vy"}, Field{&M::vz, "vz"});
};

template <>
struct Wire<GlobalPositionInt> {
  using M = GlobalPositionInt;
  static constexpr std::size_t base_field_count = 9;
  static constexpr auto fields = std::make_tuple(
      Field{&M::time_boot_ms, "time_boot_ms"}, Field{&M::lat, "lat"}, Field{&M::lon, "lon"},
      Field{&M::alt, "alt"}, Field{&M::relative_alt, "relative_alt"}, Field{&M::vx, "vx"},
      Field{&M::vy, "vy"}, Field{&M::vz, "vz"}, Field{&M::hdg, "hdg"});
};

template <>
struct Wire<GpsGlobalOrigin> {
  using M = GpsGlobalOrigin;
  static constexpr std::size_t base_field_count = 3;
  static constexpr auto fields =
      std::make_tuple(Field{&M::latitude, "latitude"}, Field{&M::longitude, "longitude"},
                      Field{&M::altitude, "altitude"}, Field{&M::time_usec, "time_usec"});
};

template <>
struct Wire<CommandLong> {
  using M = CommandLong;
  static constexpr std::size_t base_field_count = 11;
  static constexpr auto fields = std::make_tuple(
      Field{&M::param1, "param1"}, Field{&M::param2, "param2"}, Field{&M::param3, "param3"},
      Field{&M::param4, "param4"}, Field{&M::param5, "param5"}, Field{&M::param6, "param6"},
      Field{&M::param7, "param7"}, Field{&M::command, "command"},
      Field{&M::target_system, "target_system"}, Field{&M::target_component, "target_component"},
      Field{&M::confirmation, "confirmation"});
};

template <>
struct Wire<CommandAck> {
  using M = CommandAck;
  static constexpr std::size_t base_field_count = 2;
  static constexpr auto fields = std::make_tuple(
      Field{&M::command, "command"}, Field{&M::result, "result"}, Field{&M::progress, "progress"},
      Field{&M::result_param2, "result_param2"}, Field{&M::target_system, "target_system"},
      Field{&M::target_component, "target_component"});
};

template <>
struct Wire<SetPositionTargetLocalNed> {
  using M = SetPositionTargetLocalNed;
  static constexpr std::size_t base_field_count = 16;
  static constexpr auto fields = std::make_tuple(
      Field{&M::time_boot_ms, "time_boot_ms"}, Field{&M::x, "x"}, Field{&M::y, "y"},
      Field{&M::z, "z"}, Field{&M::vx, "vx"}, Field{&M::vy, "vy"}, Field{&M::vz, "vz"},
      Field{&M::afx, "afx"}, Field{&M::afy, "afy"}, Field{&M::afz, "afz"}, Field{&M::yaw, "yaw"},
      Field{&M::yaw_rate, "yaw_rate"}, Field{&M::type_mask, "type_mask"},
      Field{&M::target_system, "target_system"}, Field{&M::target_component, "target_component"},
      Field{&M::coordinate_frame, "coordinate_frame"});
};

template <>
struct Wire<PositionTargetLocalNed> {
  using M = PositionTargetLocalNed;
  static constexpr std::size_t base_field_count = 14;
  static constexpr auto fields = std::make_tuple(
      Field{&M::time_boot_ms, "time_boot_ms"}, Field{&M::x, "x"}, Field{&M::y, "y"},
      Field{&M::z, "z"}, Field{&M::vx, "vx"}, Field{&M::vy, "vy"}, Field{&M::vz, "vz"},
      Field{&M::afx, "afx"}, Field{&M::afy, "afy"}, Field{&M::afz, "afz"}, Field{&M::yaw, "yaw"},
      Field{&M::yaw_rate, "yaw_rate"}, Field{&M::type_mask, "type_mask"},
      Field{&M::coordinate_frame, "coordinate_frame"});
};

template <>
struct Wire<HomePosition> {
  using M = HomePosition;
  static constexpr std::size_t base_field_count = 10;
  static constexpr auto fields = std::make_tuple(
      Field{&M::latitude, "latitude"}, Field{&M::longitude, "longitude"},
      Field{&M::altitude, "altitude"}, Field{&M::x, "x"}, Field{&M::y, "y"}, Field{&M::z, "z"},
      Field{&M::q, "q"}, Field{&M::approach_x, "approach_x"}, Field{&M::approach_y, "approach_y"},
      Field{&M::approach_z, "approach_z"}, Field{&M::time_usec, "time_usec"});
};

template <>
struct Wire<ExtendedSysState> {
  using M = ExtendedSysState;
  static constexpr std::size_t base_field_count = 2;
  static constexpr auto fields =
      std::make_tuple(Field{&M::vtol_state, "vtol_state"}, Field{&M::landed_state, "landed_state"});
};

template <>
struct Wire<AdsbVehicle> {
  using M = AdsbVehicle;
  static constexpr std::size_t base_field_count = 13;
  static constexpr auto fields = std::make_tuple(
      Field{&M::ICAO_address, "ICAO_address"}, Field{&M::lat, "lat"}, Field{&M::lon, "lon"},
      Field{&M::altitude, "altitude"}, Field{&M::heading, "heading"},
      Field{&M::hor_velocity, "hor_velocity"}, Field{&M::ver_velocity, "ver_velocity"},
      Field{&M::flags, "flags"}, Field{&M::squawk, "squawk"},
      Field{&M::altitude_type, "altitude_type"}, Field{&M::callsign, "callsign"},
      Field{&M::emitter_type, "emitter_type"}, Field{&M::tslc, "tslc"});
};

namespace detail {

template <class T>
struct ElementOf {
  using type = T;
  static constexpr std::size_t count = 0;  // not an array
};
template <class E, std::size_t N>
struct ElementOf<std::array<E, N>> {
  using type = E;
  static constexpr std::size_t count = N;
};

/// The C type name the MAVLink generator hashes for a base type.
template <class E>
constexpr std::string_view TypeName() {
  if constexpr (std::is_same_v<E, char>)
    return "char";
  else if constexpr (std::is_same_v<E, std::uint8_t>)
    return "uint8_t";
  else if constexpr (std::is_same_v<E, std::int8_t>)
    return "int8_t";
  else if constexpr (std::is_same_v<E, std::uint16_t>)
    return "uint16_t";
  else if constexpr (std::is_same_v<E, std::int16_t>)
    return "int16_t";
  else if constexpr (std::is_same_v<E, std::uint32_t>)
    return "uint32_t";
  else if constexpr (std::is_same_v<E, std::int32_t>)
    return "int32_t";
  else if constexpr (std::is_same_v<E, std::uint64_t>)
    return "uint64_t";
  else if constexpr (std::is_same_v<E, std::int64_t>)
    return "int64_t";
  else if constexpr (std::is_same_v<E, float>)
    return "float";
  else if constexpr (std::is_same_v<E, double>)
    return "double";
  else
    static_assert(sizeof(E) == 0, "not a MAVLink base type");
}

template <class T>
constexpr std::size_t WireSize() {
  using E = typename ElementOf<T>::type;
  return sizeof(E) * (ElementOf<T>::count == 0 ? 1 : ElementOf<T>::count);
}

template <class F>
struct FieldValue;
template <class Msg, class T>
struct FieldValue<Field<Msg, T>> {
  using type = T;
};
template <class Msg, std::size_t I>
using FieldType =
    typename FieldValue<std::remove_cvref_t<decltype(std::get<I>(Wire<Msg>::fields))>>::type;

template <class Msg, std::size_t... I>
constexpr std::size_t SizeSum(std::index_sequence<I...>) {
  return (std::size_t{0} + ... + WireSize<FieldType<Msg, I>>());
}

template <class Msg, std::size_t... I>
constexpr std::uint8_t CrcExtraOf(std::index_sequence<I...>) {
  std::uint16_t crc = Crc16(Msg::kName);
  crc = Crc16(" ", crc);
  auto add = [&crc](std::string_view type, std::string_view name, std::size_t count) {
    crc = Crc16(type, crc);
    crc = Crc16(" ", crc);
    crc = Crc16(name, crc);
    crc = Crc16(" ", crc);
    if (count != 0) crc = CrcAccumulate(static_cast<std::uint8_t>(count), crc);
  };
  (add(TypeName<typename ElementOf<FieldType<Msg, I>>::type>(), std::get<I>(Wire<Msg>::fields).name,
       ElementOf<FieldType<Msg, I>>::count),
   ...);
  return static_cast<std::uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

template <class Msg, std::size_t... I>
constexpr bool SortedBySize(std::index_sequence<I...>) {
  constexpr std::array<std::size_t, sizeof...(I)> sizes{
      sizeof(typename ElementOf<FieldType<Msg, I>>::type)...};
  for (std::size_t i = 1; i < sizes.size(); ++i) {
    if (sizes[i] > sizes[i - 1]) return false;
  }
  return true;
}

/// Little-endian store and load of one scalar.
template <class E>
inline void Store(std::uint8_t* out, E value) {
  if constexpr (std::endian::native == std::endian::little || sizeof(E) == 1) {
    std::memcpy(out, &value, sizeof(E));
  } else {
    std::array<std::uint8_t, sizeof(E)> bytes;
    std::memcpy(bytes.data(), &value, sizeof(E));
    for (std::size_t i = 0; i < sizeof(E); ++i) out[i] = bytes[sizeof(E) - 1 - i];
  }
}
template <class E>
inline E Load(const std::uint8_t* in) {
  E value;
  if constexpr (std::endian::native == std::endian::little || sizeof(E) == 1) {
    std::memcpy(&value, in, sizeof(E));
  } else {
    std::array<std::uint8_t, sizeof(E)> bytes;
    for (std::size_t i = 0; i < sizeof(E); ++i) bytes[i] = in[sizeof(E) - 1 - i];
    std::memcpy(&value, bytes.data(), sizeof(E));
  }
  return value;
}

template <class T>
inline void StoreField(std::uint8_t*& out, const T& value) {
  if constexpr (ElementOf<T>::count == 0) {
    Store(out, value);
    out += sizeof(T);
  } else {
    for (const auto& element : value) StoreField(out, element);
  }
}
template <class T>
inline void LoadField(const std::uint8_t*& in, T& value) {
  if constexpr (ElementOf<T>::count == 0) {
    value = Load<T>(in);
    in += sizeof(T);
  } else {
    for (auto& element : value) LoadField(in, element);
  }
}

}  // namespace detail

/// Payload length without extensions (MAVLink 1's length) and with them.
template <class Msg>
inline constexpr std::size_t kBaseLength =
    detail::SizeSum<Msg>(std::make_index_sequence<Wire<Msg>::base_field_count>{});
template <class Msg>
inline constexpr std::size_t kFullLength = detail::SizeSum<Msg>(
    std::make_index_sequence<std::tuple_size_v<decltype(Wire<Msg>::fields)>>{});

/// CRC_EXTRA recomputed from the field list.
template <class Msg>
inline constexpr std::uint8_t kComputedCrcExtra =
    detail::CrcExtraOf<Msg>(std::make_index_sequence<Wire<Msg>::base_field_count>{});

/// Writes all kFullLength<Msg> payload bytes of `msg` to `out`.
template <class Msg>
inline void WritePayload(const Msg& msg, std::uint8_t* out) {
  std::apply([&](const auto&... field) { (detail::StoreField(out, msg.*(field.member)), ...); },
             Wire<Msg>::fields);
}

/// Reads a message from kFullLength<Msg> payload bytes (zero-extended).
template <class Msg>
inline Msg ReadPayload(const std::uint8_t* in) {
  Msg msg;
  std::apply([&](const auto&... field) { (detail::LoadField(in, msg.*(field.member)), ...); },
             Wire<Msg>::fields);
  return msg;
}

}  // namespace wellclear::mavlink
