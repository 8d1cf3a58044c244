// cdr::FromCdrInto (the readers' one conversion, from the bytes Cyclone
// holds straight into the message) against Cyclone's own deserialiser: for
// every message type it decodes, samples written by our Writer and taken
// serialised (dds_takecdr) decode to the message written, and to what
// ddsi_serdata_to_sample + FromSampleInto give; bodies of older and newer
// writers (fewer, more members) and malformed ones are handled as the
// header says.

#include "wellclear/bus/cdr.hpp"

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <gtest/gtest.h>
#include <random>
#include <string>
#include <vector>

#include "loopback_env.hpp"
#include "test_messages.hpp"

#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/reader.hpp"
#include "wellclear/bus/validation.hpp"
#include "wellclear/bus/writer.hpp"

namespace wellclear::bus {
namespace {

using namespace std::chrono_literals;
using testing::TestDomain;

static_assert(cdr::kDecodable<VehicleState> && cdr::kDecodable<Plot> && cdr::kDecodable<Track> &&
              cdr::kDecodable<ConflictAlert> && cdr::kDecodable<TruthState>);
// Sequences are not decoded here: Cyclone's deserialiser takes those.
static_assert(!cdr::kDecodable<Mission> && !cdr::kDecodable<ServiceStatus>);

// Every field of `m` set from `rng`: strings of lengths around the small
// string buffer and beyond, any doubles and integers, booleans; enums kept.
template <typename T>
void Randomise(T& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> real(-1e6, 1e6);
  const std::array<std::size_t, 6> lengths{0, 1, 7, 15, 16, 130};
  ForEachField<T>([&](const auto& field) {
    auto& v = m.*field.domain;
    using V = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<V, std::string>) {
      v.assign(lengths[rng() % lengths.size()], 'a');
      for (char& c : v) c = static_cast<char>('!' + rng() % 94);
    } else if constexpr (std::is_same_v<V, bool>) {
      v = (rng() & 1) != 0;
    } else if constexpr (std::is_floating_point_v<V>) {
      v = real(rng);
    } else if constexpr (std::is_integral_v<V>) {
      v = static_cast<V>(rng());
    } else if constexpr (std::is_same_v<V, Vec2>) {
      v = Vec2(real(rng), real(rng));
    } else if constexpr (std::is_same_v<V, Mat2>) {
      v << real(rng), real(rng), real(rng), real(rng);
    }
  });
}

// The bytes of one serialised sample, encapsulation header first.
std::vector<unsigned char> Bytes(ddsi_serdata* serdata) {
  std::vector<unsigned char> out(ddsi_serdata_size(serdata));
  ddsi_serdata_to_ser(serdata, 0, out.size(), out.data());
  return out;
}

// A writer and a reader of T's topic on one participant, which must outlive
// the serialised samples taken (they refer to the topic's type).
template <typename T>
class Loop {
 public:
  Loop() : participant_(TestDomain()), writer_(participant_), reader_(participant_) {
    EXPECT_TRUE(reader_.WaitForWriters(1, 2s));
  }
  // Writes `m` and takes it back serialised (the caller unrefs it), or null.
  ddsi_serdata* WriteAndTake(const T& m) {
    EXPECT_TRUE(writer_.Write(m).ok());
    std::array<ddsi_serdata*, 1> serdata{};
    std::array<dds_sample_info_t, 1> info{};
    // Taken as it arrives, so that no later sample replaces it.
    if (!PollUntil(
            [&] { return dds_takecdr(reader_.handle(), serdata.data(), 1, info.data(), 0) == 1; },
            2s)) {
      ADD_FAILURE() << "nothing to take";
      return nullptr;
    }
    EXPECT_TRUE(info[0].valid_data);
    return serdata[0];
  }

 private:
  Participant participant_;
  Writer<T> writer_;
  Reader<T> reader_;
};

template <typename T>
class CdrDecoding : public ::testing::Test {};
using DecodedTypes = ::testing::Types<VehicleState, Plot, Track, ConflictAlert, TruthState>;
TYPED_TEST_SUITE(CdrDecoding, DecodedTypes);

TYPED_TEST(CdrDecoding, GivesWhatWasWrittenAndWhatCyclonesDeserialiserGives) {
  using T = TypeParam;
  std::mt19937_64 rng(23);
  std::vector<T> messages{testing::Full<T>(), T{}};
  for (int i = 0; i < 60; ++i) {
    T m = testing::Full<T>();
    Randomise(m, rng);
    messages.push_back(m);
  }
  Loop<T> loop;
  using Sample = typename TopicTraits<T>::Sample;
  T ours = testing::Full<T>();  // reused, as a reader's buffer is
  for (std::size_t i = 0; i < messages.size(); ++i) {
    SCOPED_TRACE("message " + std::to_string(i));
    ddsi_serdata* taken = loop.WriteAndTake(messages[i]);
    ASSERT_NE(taken, nullptr);
    const std::vector<unsigned char> bytes = Bytes(taken);
    ddsi_serdata_unref(taken);
    ASSERT_GE(bytes.size(), 8u);
    EXPECT_EQ(bytes[0], 0x00);
    EXPECT_EQ(bytes[1], 0x09);  // D_CDR2_LE: what the decoder expects
    ASSERT_TRUE(cdr::FromCdrInto(std::span<const unsigned char>(bytes), ours));
    EXPECT_EQ(ours, messages[i]);

    // Cyclone's deserialiser on the same bytes (the one sample again).
    ddsi_serdata* again = loop.WriteAndTake(messages[i]);
    ASSERT_NE(again, nullptr);
    ASSERT_EQ(Bytes(again), bytes);
    Sample sample{};
    ASSERT_TRUE(ddsi_serdata_to_sample(again, &sample, nullptr, nullptr));
    ddsi_serdata_unref(again);
    EXPECT_EQ(ours, FromSample<T>(sample));
    dds_sample_free(&sample, TopicTraits<T>::Descriptor(), DDS_FREE_CONTENTS);
  }
}

// A Track serialised by Cyclone, as bytes.
std::vector<unsigned char> SerialisedTrack(const Track& track) {
  Loop<Track> loop;
  ddsi_serdata* taken = loop.WriteAndTake(track);
  if (taken == nullptr) return {};
  std::vector<unsigned char> bytes = Bytes(taken);
  ddsi_serdata_unref(taken);
  return bytes;
}

void PutU32(std::vector<unsigned char>& bytes, std::size_t at, std::uint32_t v) {
  std::memcpy(bytes.data() + at, &v, sizeof v);  // little-endian host, as the body
}

TEST(CdrDecodingBodies, AnOlderWritersShorterBodyLeavesTheMissingMembersZero) {
  // A writer of the first Track: its id and stamp, then the body ends.
  std::vector<unsigned char> bytes{0x00, 0x09, 0x00, 0x00};
  const std::string id = "older-1";
  std::vector<unsigned char> body(4);
  PutU32(body, 0, static_cast<std::uint32_t>(id.size() + 1));
  body.insert(body.end(), id.begin(), id.end());
  body.push_back(0);
  while (body.size() % 4 != 0) body.push_back(0);  // int64: aligned to 4 in XCDR2
  const std::int64_t stamp = 1'700'000'000'000'000'003;
  body.resize(body.size() + 8);
  std::memcpy(body.data() + body.size() - 8, &stamp, 8);
  bytes.resize(8);
  PutU32(bytes, 4, static_cast<std::uint32_t>(body.size()));
  bytes.insert(bytes.end(), body.begin(), body.end());

  Track decoded = testing::FullTrack();  // every member must be assigned
  ASSERT_TRUE(cdr::FromCdrInto(std::span<const unsigned char>(bytes), decoded));
  wellclear_Track zero{};
  Track expected = FromSample<Track>(zero);
  expected.track_id = id;
  expected.stamp_ns = stamp;
  EXPECT_EQ(decoded, expected);
}

TEST(CdrDecodingBodies, ANewerWritersLongerBodyIsReadToItsKnownMembers) {
  const Track track = testing::FullTrack();
  std::vector<unsigned char> bytes = SerialisedTrack(track);
  ASSERT_FALSE(bytes.empty());
  std::uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 4, 4);
  bytes.resize(8 + length);  // without the encapsulation's padding, if any
  for (int i = 0; i < 12; ++i) bytes.push_back(static_cast<unsigned char>(0xA0 + i));
  PutU32(bytes, 4, length + 12);
  Track decoded;
  ASSERT_TRUE(cdr::FromCdrInto(std::span<const unsigned char>(bytes), decoded));
  EXPECT_EQ(decoded, track);
}

TEST(CdrDecodingBodies, MalformedBodiesAreRefusedNotReadPast) {
  const std::vector<unsigned char> good = SerialisedTrack(testing::FullTrack());
  ASSERT_FALSE(good.empty());
  Track decoded;
  auto decodes = [&](const std::vector<unsigned char>& b) {
    return cdr::FromCdrInto(std::span<const unsigned char>(b), decoded);
  };
  ASSERT_TRUE(decodes(good));

  std::vector<unsigned char> b = good;
  b[1] = 0x01;  // CDR_LE (XCDR1): another encoding, left to Cyclone
  EXPECT_FALSE(decodes(b));
  b = good;
  PutU32(b, 4, static_cast<std::uint32_t>(good.size()));  // DHEADER past the end
  EXPECT_FALSE(decodes(b));
  b = good;
  PutU32(b, 8, 0);  // track_id of length 0: not even its NUL
  EXPECT_FALSE(decodes(b));
  b = good;
  PutU32(b, 8, 1000);  // track_id longer than the body
  EXPECT_FALSE(decodes(b));
  b = good;
  std::uint32_t id_length = 0;
  std::memcpy(&id_length, b.data() + 8, 4);
  b[12 + id_length - 1] = 'x';  // track_id without its NUL
  EXPECT_FALSE(decodes(b));
  for (std::size_t cut = 0; cut < 12 + id_length + 2; ++cut) {
    b = good;
    b.resize(cut);  // cut inside the header, the DHEADER or the first members
    EXPECT_FALSE(decodes(b)) << cut;
  }
}

TEST(CdrDecodingBodies, AnEnumValueThatIsNoEnumeratorIsDecodedForValidationToRefuse) {
  // (libFuzzer found it: the value went through the C enum type, which
  // cannot hold it.)
  std::vector<unsigned char> b = SerialisedTrack(testing::FullTrack());
  ASSERT_FALSE(b.empty());
  std::uint32_t id_length = 0;
  std::memcpy(&id_length, b.data() + 8, 4);
  const std::size_t source_at = 4 + (4 + 4 + id_length + 3) / 4 * 4 + 8;  // after id and stamp
  std::int32_t source = 0;
  std::memcpy(&source, b.data() + source_at, 4);
  ASSERT_EQ(source, static_cast<std::int32_t>(TrackSource::kAdsb));
  PutU32(b, source_at, 55);
  Track decoded;
  ASSERT_TRUE(cdr::FromCdrInto(std::span<const unsigned char>(b), decoded));
  EXPECT_EQ(static_cast<std::int32_t>(decoded.source), 55);
  EXPECT_TRUE(Validate(decoded).has_value());
}

TEST(CdrDecodingReader, DecodesEverySampleOfOurWritersItself) {
  const Participant p(TestDomain());
  Writer<Track> writer(p);
  Reader<Track> reader(p);
  ASSERT_TRUE(reader.WaitForWriters(1, 2s));
  std::vector<Track> written;
  std::mt19937_64 rng(7);
  for (int i = 0; i < 100; ++i) {
    Track t = testing::FullTrack();
    t.track_id = "T" + std::to_string(i);
    t.position = Vec2(static_cast<double>(rng() % 1000), static_cast<double>(rng() % 1000));
    written.push_back(t);
    ASSERT_TRUE(writer.Write(t).ok());
  }
  ASSERT_TRUE(writer.WaitForAcks(2s).ok());
  std::vector<Track> got;
  ASSERT_TRUE(reader.TakeAll([&](const Track& t) { got.push_back(t); }).ok());
  ASSERT_EQ(got.size(), written.size());
  std::sort(got.begin(), got.end(), [](const Track& a, const Track& b) {
    return std::stoi(a.track_id.substr(1)) < std::stoi(b.track_id.substr(1));
  });
  EXPECT_EQ(got, written);
  EXPECT_EQ(reader.received(), written.size());
  EXPECT_EQ(reader.decoded_by_cyclone(), 0u);
}

// Big-endian bytes for the test below.
template <typename V>
void PutBigEndian(std::vector<unsigned char>& out, V v) {
  unsigned char b[sizeof(V)];
  std::memcpy(b, &v, sizeof(V));
  for (std::size_t i = sizeof(V); i-- > 0;) out.push_back(b[i]);
}

TEST(CdrDecodingReader, ABigEndianWritersSampleArrivesInTheHostsOrderAndIsDecoded) {
  // A TruthState as a big-endian host serialises it (D_CDR2_BE), written as
  // is: Cyclone turns every sample into the host's byte order as it builds
  // it (from the network too), so the decoder gets D_CDR2_LE here. On a
  // big-endian host it would get D_CDR2_BE, refuse it, and the reader would
  // use Cyclone's deserialiser (which reads any encoding Cyclone accepts;
  // XCDR1 bodies of our @appendable types it refuses outright).
  TruthState truth = testing::FullTruthState();
  std::vector<unsigned char> body;
  PutBigEndian(body, static_cast<std::uint32_t>(truth.object_id.size() + 1));
  body.insert(body.end(), truth.object_id.begin(), truth.object_id.end());
  body.push_back(0);
  while (body.size() % 4 != 0) body.push_back(0);
  PutBigEndian(body, truth.stamp_ns);
  for (double v : {truth.position.x(), truth.position.y(), truth.velocity.x(), truth.velocity.y(),
                   truth.radius_m})
    PutBigEndian(body, v);
  std::vector<unsigned char> bytes{0x00, 0x08, 0x00, 0x00};  // D_CDR2_BE
  PutBigEndian(bytes, static_cast<std::uint32_t>(body.size()));
  bytes.insert(bytes.end(), body.begin(), body.end());

  const Participant p(TestDomain());
  Reader<TruthState> reader(p);
  Writer<TruthState> typed(p);  // only for the topic's serialised type
  ASSERT_TRUE(reader.WaitForWriters(1, 2s));
  ASSERT_TRUE(typed.Write(truth).ok());
  std::array<ddsi_serdata*, 1> first{};
  std::array<dds_sample_info_t, 1> info{};
  ASSERT_TRUE(PollUntil(
      [&] { return dds_takecdr(reader.handle(), first.data(), 1, info.data(), 0) == 1; }, 2s));
  const ddsi_sertype* type = first[0]->type;
  ddsrt_iovec_t iov{};
  iov.iov_base = bytes.data();
  iov.iov_len = static_cast<ddsrt_iov_len_t>(bytes.size());
  ddsi_serdata* big_endian = ddsi_serdata_from_ser_iov(type, SDK_DATA, 1, &iov, bytes.size());
  ddsi_serdata_unref(first[0]);
  ASSERT_NE(big_endian, nullptr) << "Cyclone refused the bytes";
  const dds_entity_t raw =
      dds_create_writer(p.handle(), dds_get_topic(reader.handle()), nullptr, nullptr);
  ASSERT_GT(raw, 0);
  ASSERT_EQ(dds_writecdr(raw, big_endian), DDS_RETCODE_OK);  // takes the reference
  std::vector<TruthState> got;
  ASSERT_TRUE(PollUntil(
      [&] {
        (void)reader.TakeAll([&](const TruthState& t) { got.push_back(t); });
        return !got.empty();
      },
      2s));
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], truth);
  EXPECT_EQ(reader.decoded_by_cyclone(), 0u);
  dds_delete(raw);
}

}  // namespace
}  // namespace wellclear::bus
