#include "wellclear/feeds/beast.hpp"

#include <algorithm>

namespace wellclear::feeds {
namespace {

constexpr std::uint8_t kEscape = 0x1A;
constexpr std::uint8_t kReceiverIdType = 0xE3;  // readsb net_io.c modesSendBeastOutput
constexpr std::size_t kBeastHeader = 6 + 1;     // timestamp, signal
constexpr std::size_t kReceiverIdBytes = 8;
constexpr std::size_t kMaxAvrLine = 64;  // '<' + 12 + 2 + 28 + ';' = 44, with room for blanks

constexpr const char* kAvrRejectNames[kAvrRejectCount] = {"unknown_prefix", "no_terminator",
                                                          "length", "hex_digit"};
constexpr const char* kBeastRejectNames[kBeastRejectCount] = {"beast_broken", "beast_garbage"};

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

}  // namespace

const char* BeastRejectName(BeastReject reason) {
  const auto i = static_cast<std::size_t>(reason);
  return i < static_cast<std::size_t>(kBeastRejectCount) ? kBeastRejectNames[i] : "?";
}

void BeastSplitter::Restart() {
  state_ = State::kSeek;
  have_ = need_ = 0;
  garbage_run_ = 0;
}

void BeastSplitter::EndGarbage() {
  if (garbage_run_ == 0) return;
  ++counters_.garbage_runs;
  if (on_reject_) {
    on_reject_({BeastReject::kGarbage,
                std::to_string(garbage_run_) + " bytes outside any frame before a 0x1A"},
               counters_.garbage_runs);
  }
  garbage_run_ = 0;
}

void BeastSplitter::StartType(std::uint8_t type) {
  have_ = 0;
  switch (type) {
    case '1':
      need_ = kBeastHeader + 2;
      break;
    case '2':
      need_ = kBeastHeader + 7;
      break;
    case '3':
      need_ = kBeastHeader + 14;
      break;
    case kReceiverIdType:
      ++counters_.receiver_id;
      need_ = kReceiverIdBytes;
      state_ = State::kSkip;
      return;
    case kEscape:
      // 0x1A 0x1A outside a frame is an escaped data byte: still garbage.
      counters_.garbage_bytes += 2;
      garbage_run_ += 2;
      state_ = State::kSeek;
      return;
    default:
      // '4' (status), 'P' (ping), 0xE4 (UUID), ...: skip to the next 0x1A.
      ++counters_.unknown_type;
      state_ = State::kSeek;
      return;
  }
  type_ = static_cast<char>(type);
  state_ = State::kBody;
}

void BeastSplitter::Feed(std::span<const std::uint8_t> bytes, const OnFrame& on_frame) {
  for (const std::uint8_t b : bytes) {
    switch (state_) {
      case State::kSeek:
        if (b == kEscape) {
          EndGarbage();
          state_ = State::kType;
        } else {
          ++counters_.garbage_bytes;
          ++garbage_run_;
        }
        break;
      case State::kType:
        StartType(b);
        break;
      case State::kBody:
      case State::kSkip:
        if (b == kEscape) {
          state_ = state_ == State::kBody ? State::kBodyEscape : State::kSkipEscape;
          break;
        }
        [[fallthrough]];
      case State::kBodyEscape:
      case State::kSkipEscape: {
        const bool skipping = state_ == State::kSkip || state_ == State::kSkipEscape;
        if ((state_ == State::kBodyEscape || state_ == State::kSkipEscape) && b != kEscape) {
          // A lone 0x1A inside a frame starts the next one: this frame was
          // cut short (a receiver restart, a lost TCP segment). Resync on it.
          if (!skipping) {
            ++counters_.broken;
            if (on_reject_) {
              on_reject_(
                  {BeastReject::kBroken, std::string("type '") + type_ +
                                             "' frame cut short after " + std::to_string(have_) +
                                             " of " + std::to_string(need_) + " bytes by a 0x1A"},
                  counters_.broken);
            }
          }
          StartType(b);
          break;
        }
        if (!skipping) body_[have_] = b;
        ++have_;
        state_ = skipping ? State::kSkip : State::kBody;
        if (have_ < need_) break;
        state_ = State::kSeek;
        if (skipping) break;
        RawFrame f;
        f.type = type_;
        for (std::size_t i = 0; i < 6; ++i) f.timestamp = (f.timestamp << 8) | body_[i];
        f.signal = body_[6];
        f.mlat = f.timestamp == kMlatTimestamp;
        f.length = static_cast<std::uint8_t>(need_ - kBeastHeader);
        std::copy_n(body_.begin() + kBeastHeader, f.length, f.bytes.begin());
        ++counters_.frames;
        if (f.type == '1') ++counters_.mode_ac;
        if (f.mlat) ++counters_.mlat;
        if (on_frame) on_frame(f);
        break;
      }
    }
  }
}

const char* AvrRejectName(AvrReject reason) {
  const auto i = static_cast<std::size_t>(reason);
  return i < static_cast<std::size_t>(kAvrRejectCount) ? kAvrRejectNames[i] : "?";
}

std::variant<RawFrame, AvrReject> ParseAvrLine(std::string_view line) {
  while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
  while (!line.empty() && (line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
  if (line.empty()) return AvrReject::kLength;
  // Prefixes as readsb's decodeHexMessage reads them: '*' frame only, '@'
  // 12-digit 12 MHz timestamp, '<' timestamp and 2-digit signal level.
  std::size_t header = 0;
  const char prefix = line.front();
  if (prefix == '*') {
    header = 0;
  } else if (prefix == '@') {
    header = 12;
  } else if (prefix == '<') {
    header = 14;
  } else {
    return AvrReject::kUnknownPrefix;
  }
  if (line.back() != ';') return AvrReject::kNoTerminator;
  const std::string_view hex = line.substr(1, line.size() - 2);
  if (hex.size() != header + 14 && hex.size() != header + 28) return AvrReject::kLength;
  RawFrame f;
  std::uint64_t stamp = 0;
  for (std::size_t i = 0; i < header; ++i) {
    const int v = HexValue(hex[i]);
    if (v < 0) return AvrReject::kHexDigit;
    stamp = (stamp << 4) | static_cast<std::uint64_t>(v);
  }
  if (header == 14) {
    f.signal = static_cast<std::uint8_t>(stamp & 0xFF);
    stamp >>= 8;
  }
  f.timestamp = stamp;
  f.mlat = header > 0 && stamp == kMlatTimestamp;
  const std::string_view frame = hex.substr(header);
  f.length = static_cast<std::uint8_t>(frame.size() / 2);
  f.type = f.length == 7 ? '2' : '3';
  for (std::size_t i = 0; i < f.length; ++i) {
    const int hi = HexValue(frame[2 * i]), lo = HexValue(frame[2 * i + 1]);
    if (hi < 0 || lo < 0) return AvrReject::kHexDigit;
    f.bytes[i] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  return f;
}

void AvrSplitter::Refuse(AvrReject reason, std::string_view line) {
  std::int64_t& n = counters_.rejected[static_cast<std::size_t>(reason)];
  ++n;
  if (!on_reject_) return;
  std::string text = overlong_ ? "line over 64 bytes: " : "line '";
  for (const char c : line.substr(0, 48)) text += c >= 0x20 && c < 0x7F ? c : '?';
  text += overlong_ ? "..." : line.size() > 48 ? "...'" : "'";
  on_reject_({reason, std::move(text)}, n);
}

void AvrSplitter::Line(std::string_view line, const OnFrame& on_frame) {
  const bool blank = line.find_first_not_of(" \t") == std::string_view::npos;
  if (blank && !overlong_) return;  // CR LF gives an empty line between the two
  ++counters_.lines;
  if (overlong_) return Refuse(AvrReject::kLength, line);
  auto parsed = ParseAvrLine(line);
  if (const auto* reason = std::get_if<AvrReject>(&parsed)) return Refuse(*reason, line);
  ++counters_.frames;
  if (on_frame) on_frame(std::get<RawFrame>(parsed));
}

void AvrSplitter::Feed(std::string_view bytes, const OnFrame& on_frame) {
  while (!bytes.empty()) {
    const std::size_t end = bytes.find_first_of("\r\n");
    const std::string_view piece = bytes.substr(0, end);
    if (!overlong_) {
      const std::size_t room = kMaxAvrLine - std::min(kMaxAvrLine, partial_.size());
      if (piece.size() > room) {
        overlong_ = true;  // refused for its length once the line ends
        partial_.clear();
      } else {
        partial_.append(piece);
      }
    }
    if (end == std::string_view::npos) return;
    Line(partial_, on_frame);
    partial_.clear();
    overlong_ = false;
    bytes.remove_prefix(end + 1);
  }
}

}  // namespace wellclear::feeds
