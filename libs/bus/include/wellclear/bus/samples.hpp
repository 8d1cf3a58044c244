#pragma once

/// Conversion between domain messages and idlc-generated samples, walking
/// the field lists of fields.hpp.

#include <dds/dds.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "wellclear/bus/fields.hpp"
#include "wellclear/bus/topics.hpp"

namespace wellclear::bus {
namespace detail {

template <typename Seq>
concept IdlSequence = requires(Seq seq) {
  seq._maximum;
  seq._length;
  seq._buffer;
  seq._release;
};

// Put: domain value -> sample member (allocating). Get: sample -> domain.
// All overloads are declared before any is defined so that nested types and
// sequences of them find each other.
inline void Put(const std::string& value, char*& out);
inline void Get(const char* in, std::string& value);
template <typename A>
requires std::is_arithmetic_v<A>
void Put(const A& value, A& out);
template <typename A>
requires std::is_arithmetic_v<A>
void Get(const A& in, A& value);
template <NamedEnum E, typename C>
requires std::is_enum_v<C>
void Put(const E& value, C& out);
template <NamedEnum E, typename C>
requires std::is_enum_v<C>
void Get(const C& in, E& value);
inline void Put(const Vec2& value, wellclear_Vec2& out);
inline void Get(const wellclear_Vec2& in, Vec2& value);
inline void Put(const Mat2& value, double (&out)[2][2]);
inline void Get(const double (&in)[2][2], Mat2& value);
template <typename D, IdlSequence Seq>
void Put(const std::vector<D>& value, Seq& out);
template <typename D, IdlSequence Seq>
void Get(const Seq& in, std::vector<D>& value);
template <HasFields D, typename S>
void Put(const D& value, S& out);
template <HasFields D, typename S>
void Get(const S& in, D& value);

inline void Put(const std::string& value, char*& out) { out = dds_string_dup(value.c_str()); }
inline void Get(const char* in, std::string& value) { value = in != nullptr ? in : ""; }

template <typename A>
requires std::is_arithmetic_v<A>
void Put(const A& value, A& out) { out = value; }
template <typename A>
requires std::is_arithmetic_v<A>
void Get(const A& in, A& value) { value = in; }

template <NamedEnum E, typename C>
requires std::is_enum_v<C>
void Put(const E& value, C& out) {
  out = static_cast<C>(static_cast<std::underlying_type_t<E>>(value));
}
template <NamedEnum E, typename C>
requires std::is_enum_v<C>
void Get(const C& in, E& value) {
  // Any integer may arrive; validation rejects values that are not
  // enumerators.
  value = static_cast<E>(static_cast<std::underlying_type_t<E>>(in));
}

inline void Put(const Vec2& value, wellclear_Vec2& out) {
  out.x = value.x();
  out.y = value.y();
}
inline void Get(const wellclear_Vec2& in, Vec2& value) { value = Vec2(in.x, in.y); }

inline void Put(const Mat2& value, double (&out)[2][2]) {
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 2; ++c) out[r][c] = value(r, c);
  }
}
inline void Get(const double (&in)[2][2], Mat2& value) {
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 2; ++c) value(r, c) = in[r][c];
  }
}

template <typename D, IdlSequence Seq>
void Put(const std::vector<D>& value, Seq& out) {
  using Element = std::remove_pointer_t<decltype(out._buffer)>;
  const auto n = static_cast<std::uint32_t>(value.size());
  out._maximum = n;
  out._length = n;
  out._release = true;  // dds_sample_free releases the buffer
  out._buffer = n == 0 ? nullptr : static_cast<Element*>(dds_alloc(n * sizeof(Element)));
  for (std::uint32_t i = 0; i < n; ++i) {
    out._buffer[i] = Element{};
    Put(value[i], out._buffer[i]);
  }
}
template <typename D, IdlSequence Seq>
void Get(const Seq& in, std::vector<D>& value) {
  value.resize(in._length);
  for (std::uint32_t i = 0; i < in._length; ++i) Get(in._buffer[i], value[i]);
}

template <HasFields D, typename S>
void Put(const D& value, S& out) {
  ForEachField<D>([&](const auto& field) { Put(value.*field.domain, out.*field.sample); });
}
template <HasFields D, typename S>
void Get(const S& in, D& value) {
  ForEachField<D>([&](const auto& field) { Get(in.*field.sample, value.*field.domain); });
}

}  // namespace detail

/// Fills `sample` (zero-initialised) from `value`. The sample then owns heap
/// memory — strings from dds_string_dup, sequence buffers from dds_alloc
/// with _release set — to be freed with dds_sample_free(...,
/// DDS_FREE_CONTENTS); OwnedSample does that.
template <typename T>
void ToSample(const T& value, typename TopicTraits<T>::Sample& sample) {
  detail::Put(value, sample);
}

/// Copies a received sample into a domain value; null strings become empty.
/// No validation here: see validation.hpp.
template <typename T>
T FromSample(const typename TopicTraits<T>::Sample& sample) {
  T value;
  detail::Get(sample, value);
  return value;
}

/// The same into an existing value, every field assigned: its strings and
/// vectors keep their capacity (a reader's reused buffers).
template <typename T>
void FromSampleInto(const typename TopicTraits<T>::Sample& sample, T& value) {
  detail::Get(sample, value);
}

/// N idlc samples of T's topic with the pointer array dds_take fills them
/// through; their contents (strings, sequences Cyclone allocated) freed with
/// them.
template <typename T, std::size_t N>
struct SampleBuffers {
  std::array<typename TopicTraits<T>::Sample, N> samples{};
  std::array<void*, N> pointers{};
  SampleBuffers() {
    for (std::size_t i = 0; i < N; ++i) pointers[i] = &samples[i];
  }
  ~SampleBuffers() {
    for (auto& sample : samples)
      dds_sample_free(&sample, TopicTraits<T>::Descriptor(), DDS_FREE_CONTENTS);
  }
  SampleBuffers(const SampleBuffers&) = delete;
  SampleBuffers& operator=(const SampleBuffers&) = delete;
};

/// A sample built from a domain value, freed on destruction.
template <typename T>
class OwnedSample {
 public:
  using Sample = typename TopicTraits<T>::Sample;

  explicit OwnedSample(const T& value) { ToSample(value, sample_); }
  ~OwnedSample() { dds_sample_free(&sample_, TopicTraits<T>::Descriptor(), DDS_FREE_CONTENTS); }
  OwnedSample(const OwnedSample&) = delete;
  OwnedSample& operator=(const OwnedSample&) = delete;

  [[nodiscard]] const Sample& get() const { return sample_; }

 private:
  Sample sample_{};
};

}  // namespace wellclear::bus
