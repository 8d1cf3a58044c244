#include "wellclear/record/convert.hpp"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "wellclear/bus/fields.hpp"

namespace wellclear::record {
namespace {

namespace gp = google::protobuf;
using gp::FieldDescriptor;

template <typename M>
struct IsVector : std::false_type {};
template <typename M>
struct IsVector<std::vector<M>> : std::true_type {
  using Element = M;
};

// The Protobuf type of a field holding a domain member of type M (an
// element's type for a vector), checked once per field when its table is
// built: a record.proto field of another type is a bug.
template <typename M>
constexpr FieldDescriptor::CppType CppTypeOf() {
  using T = FieldDescriptor;
  if constexpr (IsVector<M>::value) return CppTypeOf<typename IsVector<M>::Element>();
  if constexpr (bus::NamedEnum<M>) return T::CPPTYPE_ENUM;
  if constexpr (std::is_same_v<M, std::string>) return T::CPPTYPE_STRING;
  if constexpr (std::is_same_v<M, double>) return T::CPPTYPE_DOUBLE;
  if constexpr (std::is_same_v<M, std::int64_t>) return T::CPPTYPE_INT64;
  if constexpr (std::is_same_v<M, std::uint32_t>) return T::CPPTYPE_UINT32;
  if constexpr (std::is_same_v<M, bool>) return T::CPPTYPE_BOOL;
  return T::CPPTYPE_MESSAGE;  // Vec2, Mat2 and the field-table structs
}

template <bus::HasFields T>
constexpr std::size_t kFieldCount = std::tuple_size_v<decltype(bus::Fields<T>::kAll)>;

// The Protobuf fields of T's field table, in table order, looked up by IDL
// name in T's Protobuf message the first time T is converted; with the
// message's reflection, so that a conversion asks for neither again (each
// request costs a descriptor-table check, a tenth of the conversion).
template <bus::HasFields T>
struct FieldTable {
  std::array<const FieldDescriptor*, kFieldCount<T>> fields{};
  const gp::Reflection* reflection = nullptr;
};

template <bus::HasFields T>
const FieldTable<T>& TableOf(const gp::Message& message) {
  static const FieldTable<T> kTable = [&message] {
    const gp::Descriptor& type = *message.GetDescriptor();
    FieldTable<T> table;
    table.reflection = message.GetReflection();
    std::size_t i = 0;
    bus::ForEachField<T>([&](const auto& field) {
      using Member = std::remove_cvref_t<decltype(std::declval<T>().*field.domain)>;
      const FieldDescriptor* fd = type.FindFieldByName(std::string(field.name));
      if (fd == nullptr || fd->cpp_type() != CppTypeOf<Member>() ||
          fd->is_repeated() != IsVector<Member>::value) {
        throw std::logic_error("record.proto: " + type.full_name() + "." + std::string(field.name) +
                               " is missing or not the IDL's type");
      }
      table.fields[i++] = fd;
    });
    return table;
  }();
  return kTable;
}

// Domain -> Protobuf: one member into field `fd` of `out`.
template <bus::HasFields T>
void PutMessage(const T& value, gp::Message& out);

void PutMessage(const Vec2& v, gp::Message& out) {
  auto& p = static_cast<pb::Vec2&>(out);
  p.set_x(v.x());
  p.set_y(v.y());
}

void PutMessage(const Mat2& m, gp::Message& out) {
  auto& p = static_cast<pb::Mat2&>(out);
  p.set_xx(m(0, 0));
  p.set_xy(m(0, 1));
  p.set_yx(m(1, 0));
  p.set_yy(m(1, 1));
}

template <typename M>
void PutField(const M& value, gp::Message& out, const FieldDescriptor* fd,
              const gp::Reflection* r) {
  if constexpr (std::is_same_v<M, std::string>) {
    r->SetString(&out, fd, value);
  } else if constexpr (std::is_same_v<M, double>) {
    r->SetDouble(&out, fd, value);
  } else if constexpr (std::is_same_v<M, std::int64_t>) {
    r->SetInt64(&out, fd, value);
  } else if constexpr (std::is_same_v<M, std::uint32_t>) {
    r->SetUInt32(&out, fd, value);
  } else if constexpr (std::is_same_v<M, bool>) {
    r->SetBool(&out, fd, value);
  } else if constexpr (bus::NamedEnum<M>) {
    // Both enums have the IDL's values.
    r->SetEnumValue(&out, fd, static_cast<int>(value));
  } else if constexpr (IsVector<M>::value) {
    for (const auto& element : value) PutMessage(element, *r->AddMessage(&out, fd));
  } else {
    PutMessage(value, *r->MutableMessage(&out, fd));
  }
}

template <bus::HasFields T>
void PutMessage(const T& value, gp::Message& out) {
  const FieldTable<T>& table = TableOf<T>(out);
  std::size_t i = 0;
  bus::ForEachField<T>([&](const auto& field) {
    PutField(value.*field.domain, out, table.fields[i++], table.reflection);
  });
}

// Protobuf -> domain. `error` keeps the first problem; `owner` names the
// message in it ("track" for "track.status: unknown enumerator 9").
struct Reading {
  std::string_view owner;
  std::optional<Error> error;
};

template <bus::HasFields T>
void GetMessage(const gp::Message& in, T& value, Reading& reading);

void GetMessage(const gp::Message& in, Vec2& v, Reading& /*reading*/) {
  const auto& p = static_cast<const pb::Vec2&>(in);
  v = Vec2(p.x(), p.y());
}

void GetMessage(const gp::Message& in, Mat2& m, Reading& /*reading*/) {
  const auto& p = static_cast<const pb::Mat2&>(in);
  m << p.xx(), p.xy(), p.yx(), p.yy();
}

template <typename M>
void GetField(const gp::Message& in, const FieldDescriptor* fd, const gp::Reflection* r, M& value,
              Reading& reading) {
  if constexpr (std::is_same_v<M, std::string>) {
    std::string scratch;
    value = r->GetStringReference(in, fd, &scratch);
  } else if constexpr (std::is_same_v<M, double>) {
    value = r->GetDouble(in, fd);
  } else if constexpr (std::is_same_v<M, std::int64_t>) {
    value = r->GetInt64(in, fd);
  } else if constexpr (std::is_same_v<M, std::uint32_t>) {
    value = r->GetUInt32(in, fd);
  } else if constexpr (std::is_same_v<M, bool>) {
    value = r->GetBool(in, fd);
  } else if constexpr (bus::NamedEnum<M>) {
    const int number = r->GetEnumValue(in, fd);
    value = static_cast<M>(number);
    if (!bus::IsKnown(value) && !reading.error) {
      reading.error = Error{std::string(reading.owner) + "." + fd->name() +
                            ": unknown enumerator " + std::to_string(number)};
    }
  } else if constexpr (IsVector<M>::value) {
    const int n = r->FieldSize(in, fd);
    value.resize(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k)
      GetMessage(r->GetRepeatedMessage(in, fd, k), value[static_cast<std::size_t>(k)], reading);
  } else {
    GetMessage(r->GetMessage(in, fd), value, reading);
  }
}

template <bus::HasFields T>
void GetMessage(const gp::Message& in, T& value, Reading& reading) {
  const FieldTable<T>& table = TableOf<T>(in);
  std::size_t i = 0;
  bus::ForEachField<T>([&](const auto& field) {
    GetField(in, table.fields[i++], table.reflection, value.*field.domain, reading);
  });
}

// Entry's reflection and its `sample` oneof, asked for once.
const gp::Reflection& EntryReflection() {
  static const gp::Reflection* const kReflection = pb::Entry::default_instance().GetReflection();
  return *kReflection;
}
const gp::OneofDescriptor* SampleOneof() {
  static const gp::OneofDescriptor* const kOneof =
      pb::Entry::descriptor()->FindOneofByName("sample");
  return kOneof;
}

// The field of Entry's `sample` oneof that holds a T.
template <RecordedDomain T>
const FieldDescriptor* EntryField() {
  static const FieldDescriptor* const kField = [] {
    const gp::OneofDescriptor* oneof = SampleOneof();
    for (int k = 0; oneof != nullptr && k < oneof->field_count(); ++k) {
      if (oneof->field(k)->message_type() == ProtoOf<T>::descriptor()) return oneof->field(k);
    }
    throw std::logic_error("record.proto: Entry.sample has no " +
                           ProtoOf<T>::descriptor()->full_name());
  }();
  return kField;
}

}  // namespace

namespace detail {

void PutSample(typename RefVariant<RecordedTypes, ConstPtr>::type sample, gp::Message& out) {
  std::visit([&out](const auto* m) { PutMessage(*m, out); }, sample);
}

Result<void> GetSample(const gp::Message& in,
                       typename RefVariant<RecordedTypes, Ptr>::type sample) {
  return std::visit(
      [&in](auto* m) -> Result<void> {
        using T = std::remove_pointer_t<decltype(m)>;
        Reading reading{EntryField<T>()->name(), std::nullopt};
        GetMessage(in, *m, reading);
        if (reading.error) return *reading.error;
        return {};
      },
      sample);
}

}  // namespace detail

pb::Entry ToProto(const RecordedEntry& entry) {
  pb::Entry p;
  p.set_topic(entry.topic);
  p.set_receive_time_ns(entry.receive_time_ns);
  std::visit(
      [&p](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        PutMessage(m, *EntryReflection().MutableMessage(&p, EntryField<T>()));
      },
      entry.sample);
  return p;
}

Result<RecordedEntry> FromProto(const pb::Entry& p) {
  const FieldDescriptor* held = EntryReflection().GetOneofFieldDescriptor(p, SampleOneof());
  std::optional<Result<RecordedEntry>> out;
  auto read_as = [&](auto recorded) {
    using T = typename decltype(recorded)::Domain;
    if (out || held != EntryField<T>()) return;
    RecordedEntry entry{p.topic(), p.receive_time_ns(), T{}};
    Result<void> read =
        detail::GetSample(EntryReflection().GetMessage(p, held), &std::get<T>(entry.sample));
    out = read ? Result<RecordedEntry>(std::move(entry)) : Result<RecordedEntry>(read.error());
  };
  std::apply([&](auto... recorded) { (read_as(recorded), ...); }, RecordedTypes{});
  if (out) return std::move(*out);
  return Error{"entry on '" + p.topic() + "' holds no sample"};
}

pb::Header ToProto(const RecordingHeader& header) {
  pb::Header p;
  p.set_format_version(header.format_version);
  if (header.origin) {
    pb::GeodeticOrigin* origin = p.mutable_origin();
    origin->set_latitude_deg(header.origin->latitude_deg);
    origin->set_longitude_deg(header.origin->longitude_deg);
    origin->set_height_m(header.origin->height_m);
  }
  p.set_description(header.description);
  p.set_start_time_ns(header.start_time_ns);
  return p;
}

RecordingHeader FromProto(const pb::Header& p) {
  RecordingHeader header;
  header.format_version = p.format_version();
  if (p.has_origin()) {
    header.origin = GeodeticOrigin{p.origin().latitude_deg(), p.origin().longitude_deg(),
                                   p.origin().height_m()};
  }
  header.description = p.description();
  header.start_time_ns = p.start_time_ns();
  return header;
}

}  // namespace wellclear::record
