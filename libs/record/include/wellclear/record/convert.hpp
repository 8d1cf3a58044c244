#pragma once

/// Domain messages (wellclear/core/messages.hpp) to the Protobuf messages of
/// idl/proto/wellclear/record.proto and back, field by field. Every field
/// survives the round trip exactly (doubles bit for bit). From Protobuf, an
/// enumerator outside the IDL enum (a file written by a newer version, or
/// damaged) is an Error naming the field and the value; an absent
/// sub-message (vector, matrix) reads as zero, as proto3 defines it.

#include "wellclear/core/messages.hpp"
#include "wellclear/core/result.hpp"
#include "wellclear/record.pb.h"  // generated from idl/proto/wellclear/record.proto
#include "wellclear/record/entry.hpp"

namespace wellclear::record {

pb::VehicleState ToProto(const VehicleState& message);
pb::Mission ToProto(const Mission& message);
pb::Plot ToProto(const Plot& message);
pb::Track ToProto(const Track& message);
pb::ConflictAlert ToProto(const ConflictAlert& message);
pb::TruthState ToProto(const TruthState& message);
pb::ServiceStatus ToProto(const ServiceStatus& message);
pb::Entry ToProto(const RecordedEntry& entry);
pb::Header ToProto(const RecordingHeader& header);

Result<VehicleState> FromProto(const pb::VehicleState& message);
Result<Mission> FromProto(const pb::Mission& message);
Result<Plot> FromProto(const pb::Plot& message);
Result<Track> FromProto(const pb::Track& message);
Result<ConflictAlert> FromProto(const pb::ConflictAlert& message);
Result<TruthState> FromProto(const pb::TruthState& message);
Result<ServiceStatus> FromProto(const pb::ServiceStatus& message);
/// An entry without a sample is an Error.
Result<RecordedEntry> FromProto(const pb::Entry& entry);
RecordingHeader FromProto(const pb::Header& header);

}  // namespace wellclear::record
