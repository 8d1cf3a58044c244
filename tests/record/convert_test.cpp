// Domain messages to the Protobuf messages of record.proto and back.
#include "wellclear/record/convert.hpp"

#include <cstddef>
#include <gtest/gtest.h>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "../bus/test_messages.hpp"
#include "sample_messages.hpp"

namespace wellclear::record {
namespace {

using namespace testing;

template <typename T>
T RoundTrip(const T& message) {
  const auto proto = ToProto(message);
  // Through the bytes too: what a file holds.
  std::decay_t<decltype(proto)> parsed;
  EXPECT_TRUE(parsed.ParseFromString(proto.SerializeAsString()));
  Result<T> back = FromProto(parsed);
  EXPECT_TRUE(back.ok()) << back.error().message;
  return std::move(back).value();
}

template <typename T>
class ConvertEachType : public ::testing::Test {};

TYPED_TEST_SUITE(ConvertEachType, bus::testing::AllTopicTypes);

// Every field of every sample message differs from its default, so equality
// after the round trip means each field was carried.
TYPED_TEST(ConvertEachType, RoundTripsEveryField) {
  EXPECT_EQ(RoundTrip(bus::testing::Full<TypeParam>()), bus::testing::Full<TypeParam>());
}

TYPED_TEST(ConvertEachType, SampleMessageSetsEveryFieldOffItsDefault) {
  // Guards the round-trip test above: a default-valued field would pass it
  // even if the conversion dropped it.
  const auto proto = ToProto(bus::testing::Full<TypeParam>());
  std::vector<const google::protobuf::FieldDescriptor*> set;
  proto.GetReflection()->ListFields(proto, &set);  // proto3: only fields not at their default
  EXPECT_EQ(set.size(), static_cast<std::size_t>(proto.GetDescriptor()->field_count()));
}

TEST(Convert, EntriesRoundTripWithTopicAndReceiveTime) {
  for (const RecordedEntry& entry : SampleEntries()) {
    Result<RecordedEntry> back = FromProto(ToProto(entry));
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back.value(), entry) << entry.topic;
  }
}

TEST(Convert, HeaderRoundTripsWithAndWithoutOrigin) {
  RecordingHeader header{1, GeodeticOrigin{53.35, -6.26, 85.5}, "host h, wellclear-record", 42};
  EXPECT_EQ(FromProto(ToProto(header)), header);
  header.origin.reset();
  EXPECT_FALSE(ToProto(header).has_origin());
  EXPECT_EQ(FromProto(ToProto(header)), header);
}

TEST(Convert, EnumeratorsHaveTheIdlLiterals) {
  for (std::size_t i = 0; i < kVehicleModeNames.size(); ++i) {
    EXPECT_EQ(pb::VehicleMode_Name(static_cast<int>(i)), kVehicleModeNames[i]);
  }
  for (std::size_t i = 0; i < kTrackSourceNames.size(); ++i) {
    EXPECT_EQ(pb::TrackSource_Name(static_cast<int>(i)), kTrackSourceNames[i]);
  }
  for (std::size_t i = 0; i < kTrackStatusNames.size(); ++i) {
    EXPECT_EQ(pb::TrackStatus_Name(static_cast<int>(i)), kTrackStatusNames[i]);
  }
  for (std::size_t i = 0; i < kAlertLevelNames.size(); ++i) {
    EXPECT_EQ(pb::AlertLevel_Name(static_cast<int>(i)), kAlertLevelNames[i]);
  }
  for (std::size_t i = 0; i < kServiceStateNames.size(); ++i) {
    EXPECT_EQ(pb::ServiceState_Name(static_cast<int>(i)), kServiceStateNames[i]);
  }
  EXPECT_EQ(pb::VehicleMode_descriptor()->value_count(),
            static_cast<int>(kVehicleModeNames.size()));
  EXPECT_EQ(pb::TrackSource_descriptor()->value_count(),
            static_cast<int>(kTrackSourceNames.size()));
  EXPECT_EQ(pb::TrackStatus_descriptor()->value_count(),
            static_cast<int>(kTrackStatusNames.size()));
  EXPECT_EQ(pb::AlertLevel_descriptor()->value_count(), static_cast<int>(kAlertLevelNames.size()));
  EXPECT_EQ(pb::ServiceState_descriptor()->value_count(),
            static_cast<int>(kServiceStateNames.size()));
}

TEST(Convert, UnknownEnumeratorIsAnErrorNamingTheField) {
  pb::Track track = ToProto(bus::testing::FullTrack());
  track.set_status(static_cast<pb::TrackStatus>(9));
  const Result<Track> back = FromProto(track);
  ASSERT_FALSE(back.ok());
  EXPECT_EQ(back.error().message, "track.status: unknown enumerator 9");

  pb::Entry entry = ToProto(SampleEntries()[0]);
  entry.mutable_vehicle_state()->set_mode(static_cast<pb::VehicleMode>(-1));
  const Result<RecordedEntry> bad = FromProto(entry);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, "vehicle_state.mode: unknown enumerator -1");
}

TEST(Convert, EntryWithoutSampleIsAnError) {
  pb::Entry entry;
  entry.set_topic("wellclear/track");
  const Result<RecordedEntry> back = FromProto(entry);
  ASSERT_FALSE(back.ok());
  EXPECT_EQ(back.error().message, "entry on 'wellclear/track' holds no sample");
}

TEST(ShiftStamps, MovesEveryStampOfEverySampleByTheOffset) {
  constexpr std::int64_t kOffset = 5'000'000'123;
  for (const RecordedEntry& entry : SampleEntries()) {
    Sample shifted = entry.sample;
    ShiftStamps(shifted, kOffset);
    std::visit(
        [&](auto& m) {
          using T = std::decay_t<decltype(m)>;
          const T& original = std::get<T>(entry.sample);
          EXPECT_EQ(m.stamp_ns, original.stamp_ns + kOffset) << entry.topic;
          if constexpr (std::is_same_v<T, ConflictAlert>) {
            EXPECT_EQ(m.since_ns, original.since_ns + kOffset);
          }
          if constexpr (std::is_same_v<T, ServiceStatus>) {
            EXPECT_EQ(m.start_stamp_ns, original.start_stamp_ns + kOffset);
          }
          // Nothing else changes: shifting back gives the original.
          T back = m;
          Sample s = back;
          ShiftStamps(s, -kOffset);
          EXPECT_EQ(std::get<T>(s), original) << entry.topic;
        },
        shifted);
  }
}

}  // namespace
}  // namespace wellclear::record
