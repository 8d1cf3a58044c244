#pragma once

/// Domain messages (wellclear/core/messages.hpp) to the Protobuf messages of
/// idl/proto/wellclear/record.proto and back. There is no per-type mapping:
/// the conversion walks the bus's field tables (wellclear/bus/fields.hpp)
/// and finds each Protobuf field by its IDL name, which record.proto shares.
/// Every field survives the round trip exactly (doubles bit for bit). From
/// Protobuf, an enumerator outside the IDL enum (a file written by a newer
/// version, or damaged) is an Error naming the field and the value; an
/// absent sub-message (vector, matrix) reads as zero, as proto3 defines it.

#include <tuple>
#include <type_traits>
#include <variant>

#include "wellclear/core/messages.hpp"
#include "wellclear/core/result.hpp"
#include "wellclear/record.pb.h"  // generated from idl/proto/wellclear/record.proto
#include "wellclear/record/entry.hpp"

namespace wellclear::record {

/// A recorded domain type and its Protobuf message.
template <typename D, typename P>
struct Recorded {
  using Domain = D;
  using Proto = P;
};

/// Every recorded type, in the order of Sample.
using RecordedTypes =
    std::tuple<Recorded<VehicleState, pb::VehicleState>, Recorded<Mission, pb::Mission>,
               Recorded<Plot, pb::Plot>, Recorded<Track, pb::Track>,
               Recorded<ConflictAlert, pb::ConflictAlert>, Recorded<TruthState, pb::TruthState>,
               Recorded<ServiceStatus, pb::ServiceStatus>>;

namespace detail {
// ::type is the Proto (kToProto) or Domain of the entry of `List` whose other
// side is Key; no ::type when Key is not recorded.
template <typename Key, bool kToProto, typename List>
struct Lookup {};
template <typename Key, bool kToProto, typename First, typename... Rest>
struct Lookup<Key, kToProto, std::tuple<First, Rest...>>
    : std::conditional_t<std::is_same_v<Key, std::conditional_t<kToProto, typename First::Domain,
                                                                typename First::Proto>>,
                         std::type_identity<std::conditional_t<kToProto, typename First::Proto,
                                                               typename First::Domain>>,
                         Lookup<Key, kToProto, std::tuple<Rest...>>> {};
}  // namespace detail

/// pb::Track for Track, and so on.
template <typename D>
using ProtoOf = typename detail::Lookup<D, true, RecordedTypes>::type;
/// Track for pb::Track, and so on.
template <typename P>
using DomainOf = typename detail::Lookup<P, false, RecordedTypes>::type;

template <typename D>
concept RecordedDomain = requires {
  typename ProtoOf<D>;
};
template <typename P>
concept RecordedProto = requires {
  typename DomainOf<P>;
};

namespace detail {
template <typename List, template <typename> class Ref>
struct RefVariant;
template <typename... R, template <typename> class Ref>
struct RefVariant<std::tuple<R...>, Ref> {
  using type = std::variant<Ref<typename R::Domain>...>;
};
template <typename T>
using ConstPtr = const T*;
template <typename T>
using Ptr = T*;

/// Writes every field of the pointed-to message into `out` (its ProtoOf).
void PutSample(typename RefVariant<RecordedTypes, ConstPtr>::type sample,
               google::protobuf::Message& out);
/// Reads every field of `in` (its ProtoOf) into the pointed-to message; an
/// Error names an unknown enumerator.
Result<void> GetSample(const google::protobuf::Message& in,
                       typename RefVariant<RecordedTypes, Ptr>::type sample);
}  // namespace detail

/// The Protobuf form of a recorded message.
template <RecordedDomain D>
ProtoOf<D> ToProto(const D& message) {
  ProtoOf<D> out;
  detail::PutSample(&message, out);
  return out;
}

/// The domain form of a recorded Protobuf message, or an Error naming an
/// unknown enumerator.
template <RecordedProto P>
Result<DomainOf<P>> FromProto(const P& message) {
  DomainOf<P> out;
  if (Result<void> read = detail::GetSample(message, &out); !read) return read.error();
  return out;
}

pb::Entry ToProto(const RecordedEntry& entry);
pb::Header ToProto(const RecordingHeader& header);
/// An entry without a sample is an Error.
Result<RecordedEntry> FromProto(const pb::Entry& entry);
RecordingHeader FromProto(const pb::Header& header);

}  // namespace wellclear::record
