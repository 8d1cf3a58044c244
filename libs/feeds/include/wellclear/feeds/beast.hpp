#pragma once

// Raw Mode S framing as receivers serve it (readsb, dump1090):
//
// Beast binary, TCP port 30005 — each frame is
//     0x1A  type  timestamp(6)  signal(1)  payload
//   type '1' Mode A/C (2 payload bytes), '2' Mode S short (7), '3' Mode S
//   long (14); timestamp a big-endian 48-bit count of a 12 MHz clock. Any
//   0x1A after the leading one is sent twice (readsb net_io.c,
//   modesSendBeastOutput / netTimestamp). readsb also sends 0x1A 0xE3 and an
//   8-byte receiver id before frames from another receiver (net_io.c: "0x1a
//   0xe3 receiverId(2*8)"): skipped and counted, like any other type.
//   A frame a multilateration server synthesised carries the timestamp
//   0xFF004D4C4154 ("\xFF\0MLAT"; readsb.h MAGIC_MLAT_TIMESTAMP, set by
//   mlat-client; readsb mode_s.c marks such frames SOURCE_MLAT).
//
// AVR text, TCP port 30002 — one frame a line, CR and/or LF ended:
//     *8D4840D6202CC371C32CE0576098;          frame only
//     @0123456789AB8D4840D6202CC371C32CE0576098;   12 hex digits of 12 MHz time, frame
//     <0123456789ABCD8D4840...;                12 timestamp digits, 2 signal digits, frame
//   with 14 or 28 hex digits of frame (readsb net_io.c decodeHexMessage).

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace wellclear::feeds {

inline constexpr std::uint64_t kMlatTimestamp = 0xFF004D4C4154;  ///< readsb.h MAGIC_MLAT_TIMESTAMP

/// One raw frame from a Beast or AVR stream.
struct RawFrame {
  char type = '3';              ///< '1' Mode A/C, '2' Mode S short, '3' Mode S long
  std::uint64_t timestamp = 0;  ///< 48-bit, 12 MHz receiver clock (0: none given)
  std::uint8_t signal = 0;      ///< signal level byte (0: none given)
  bool mlat = false;            ///< timestamp == kMlatTimestamp: multilateration result
  std::uint8_t length = 0;      ///< payload bytes: 2, 7 or 14
  std::array<std::uint8_t, 14> bytes{};
  [[nodiscard]] std::span<const std::uint8_t> payload() const { return {bytes.data(), length}; }
};

/// Why bytes of a Beast stream gave no frame (handed to on_reject).
enum class BeastReject {
  kBroken,   ///< a frame cut short by an unescaped 0x1A (the next frame starts there)
  kGarbage,  ///< a run of bytes outside any frame, ended by the next 0x1A
};
inline constexpr int kBeastRejectCount = 2;
const char* BeastRejectName(BeastReject reason);  ///< "beast_broken", "beast_garbage"

struct BeastError {
  BeastReject reason;
  std::string message;
};

struct BeastCounters {
  std::int64_t frames = 0;         ///< frames handed out (types '1', '2', '3')
  std::int64_t mode_ac = 0;        ///< of which type '1'
  std::int64_t mlat = 0;           ///< of which marked MLAT
  std::int64_t receiver_id = 0;    ///< 0xE3 receiver-id frames skipped
  std::int64_t unknown_type = 0;   ///< other types ('4' status, 'P' ping, ...) skipped
  std::int64_t broken = 0;         ///< frames cut short by an unescaped 0x1A (resynchronised)
  std::int64_t garbage_bytes = 0;  ///< bytes outside any frame
  std::int64_t garbage_runs = 0;   ///< runs of them (each ended by a 0x1A)
};

/// Cuts a Beast byte stream (any split into chunks) into frames; state
/// carries over between Feed calls. After garbage or a frame cut short it
/// resynchronises at the next lone 0x1A. A broken frame and a run of
/// garbage are counted and handed to `on_reject` with that reason's count so
/// far (for rate-limited logging).
class BeastSplitter {
 public:
  using OnFrame = std::function<void(const RawFrame&)>;
  using OnReject = std::function<void(const BeastError&, std::int64_t reason_count)>;
  explicit BeastSplitter(OnReject on_reject = {}) : on_reject_(std::move(on_reject)) {}
  void Feed(std::span<const std::uint8_t> bytes, const OnFrame& on_frame);
  void Feed(std::string_view bytes, const OnFrame& on_frame) {
    Feed(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                       bytes.size()),
         on_frame);
  }
  /// A new connection: a partial frame of the old one is dropped.
  void Restart();
  [[nodiscard]] const BeastCounters& counters() const { return counters_; }

 private:
  enum class State : std::uint8_t { kSeek, kType, kBody, kBodyEscape, kSkip, kSkipEscape };
  void StartType(std::uint8_t type);
  void EndGarbage();
  OnReject on_reject_;
  State state_ = State::kSeek;
  std::int64_t garbage_run_ = 0;  ///< bytes of the current run
  char type_ = 0;
  std::size_t need_ = 0;  ///< body bytes of the current frame
  std::size_t have_ = 0;
  std::array<std::uint8_t, 21> body_{};  ///< timestamp, signal, payload (unescaped)
  BeastCounters counters_;
};

/// Why an AVR line was refused.
enum class AvrReject {
  kUnknownPrefix,  ///< not '*', '@' or '<' (e.g. '%' or ':' dialects, or garbage)
  kNoTerminator,   ///< no ';' at the end
  kLength,         ///< not 14 or 28 frame hex digits (after the timestamp)
  kHexDigit,       ///< a character that is not a hex digit
};
inline constexpr int kAvrRejectCount = 4;
const char* AvrRejectName(AvrReject reason);

struct AvrError {
  AvrReject reason;
  std::string message;  ///< the line's start, non-printable bytes as '?'
};

/// Parses one AVR line (line end already removed; blanks around it allowed).
std::variant<RawFrame, AvrReject> ParseAvrLine(std::string_view line);

struct AvrCounters {
  std::int64_t lines = 0;   ///< non-empty lines
  std::int64_t frames = 0;  ///< lines that parsed
  std::array<std::int64_t, kAvrRejectCount> rejected{};
};

/// Cuts an AVR byte stream (any split) at CR or LF into lines, parses them
/// and hands out the frames; refused lines are counted by reason and handed
/// to `on_reject` with that reason's count so far. Lines longer than 64
/// bytes are refused for their length without buffering more.
class AvrSplitter {
 public:
  using OnFrame = std::function<void(const RawFrame&)>;
  using OnReject = std::function<void(const AvrError&, std::int64_t reason_count)>;
  explicit AvrSplitter(OnReject on_reject = {}) : on_reject_(std::move(on_reject)) {}
  void Feed(std::string_view bytes, const OnFrame& on_frame);
  void Restart() {
    partial_.clear();
    overlong_ = false;
  }
  [[nodiscard]] const AvrCounters& counters() const { return counters_; }

 private:
  void Line(std::string_view line, const OnFrame& on_frame);
  void Refuse(AvrReject reason, std::string_view line);
  OnReject on_reject_;
  std::string partial_;
  bool overlong_ = false;
  AvrCounters counters_;
};

}  // namespace wellclear::feeds
