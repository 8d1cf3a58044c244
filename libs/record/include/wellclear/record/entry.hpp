#pragma once

/// What a recording holds (issue 8, "Recording"): a header, then the samples
/// received on the wellclear topics, each with its topic and receive time.
/// Plain domain types (wellclear/core/messages.hpp); the Protobuf form is in
/// convert.hpp, the file format in log_file.hpp.

#include <cstdint>
#include <optional>
#include <string>
#include <variant>

#include "wellclear/core/messages.hpp"
#include "wellclear/core/time.hpp"

namespace wellclear::record {

/// One sample of any topic type, in the order of bus::TopicTypes.
using Sample =
    std::variant<VehicleState, Mission, Plot, Track, ConflictAlert, TruthState, ServiceStatus>;

/// One received sample.
struct RecordedEntry {
  std::string topic;            ///< DDS topic name, e.g. "wellclear/track"
  StampNs receive_time_ns = 0;  ///< recorder's wall clock when the sample was taken
  Sample sample;

  bool operator==(const RecordedEntry&) const = default;
};

/// WGS-84 geodetic origin of the local tangent plane.
struct GeodeticOrigin {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;  ///< above the ellipsoid

  bool operator==(const GeodeticOrigin&) const = default;
};

/// The first record of a file.
struct RecordingHeader {
  std::uint32_t format_version = 0;      ///< set by the writer (kFormatVersion)
  std::optional<GeodeticOrigin> origin;  ///< absent when not known
  std::string description;               ///< free text: host, command line
  StampNs start_time_ns = 0;             ///< wall clock when recording began

  bool operator==(const RecordingHeader&) const = default;
};

/// Adds `offset_ns` to every time stamp the sample carries (stamp_ns, and
/// ConflictAlert::since_ns, ServiceStatus::start_stamp_ns): a replay that
/// restamps shifts recorded samples to the replay's clock so that readers
/// with staleness checks accept them.
void ShiftStamps(Sample& sample, std::int64_t offset_ns);

}  // namespace wellclear::record
