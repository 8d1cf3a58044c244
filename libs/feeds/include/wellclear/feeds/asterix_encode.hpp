#pragma once

// ASTERIX encoding from the decoder's own structs (wellclear/feeds/
// asterix.hpp): one record, or one data block of records of one category,
// for the traffic simulator to send what radars, ADS-B ground stations and
// trackers send. Only the fields those structs carry are written, in the
// items and UAP positions of the editions cited there ([048] Ed. 1.32,
// [034] Ed. 1.29, [021] Ed. 2.7, [062] Ed. 1.21); an optional left empty
// leaves its item out, and the FSPEC has as few octets as the highest FRN
// present needs [P1 record]. AsterixDecoder reads the output back to the
// same fields, to each item's LSB.
//
// Values:
//  * rounded to the nearest LSB (halves away from zero);
//  * angles (THETA, headings, track angle, sector) taken modulo 360 °, and
//    a longitude that rounds to +180 ° in a 24-bit field (I021/130,
//    I034/120, which end one LSB below +180 °) written as −180 °, the same
//    meridian;
//  * times of day refused outside 0 ≤ t < 86400 s; one that rounds up to
//    86400 s is written as 0 (midnight, [048] 140 "reset to zero");
//  * I021/160 ground speed at or above the field's 2 NM/s written as its
//    largest value with RE set, as [021] 160 note 1 says; `ground_speed_
//    exceeded` sets RE as well. I021/140 geometric height at or above
//    0x7FFF × 6.25 ft (204793.75 ft), or with `geometric_height_exceeded`,
//    written as 0x7FFF, the "greater than" indication of [021] 140 note 2;
//  * everything else refused when the field's bits cannot hold it: NaN or
//    infinite values, latitudes beyond ±90 °, longitudes beyond ±180 °,
//    negative or too large ranges, speeds, periods and σs, signed values
//    beyond the two's complement range (I048/090 FL −2048…2047.75, I021/145
//    and I062/136 FL −8192…8191.75, I062/135 CTB −4096…4095.75, I062/130
//    −204800…204793.75 ft, I062/100 X/Y ±4194304 m, I062/185 ±8192 m/s),
//    codes wider than their field (Mode-3/A above 07777, addresses above
//    0xFFFFFF, I048/161 and I021/161 track numbers above 4095, the
//    I021/040 and /090 and I062/080 small integers), call signs of more
//    than 8 characters or with one outside ICAO Annex 10 Vol IV Table 3-9
//    ('A'–'Z', '0'–'9', space). The ranges the editions state inside those
//    (e.g. I021/145 "−15 ≤ FL < 1500") are not enforced: the decoder reads
//    any value the bits hold, and the encoder writes it back.
// A refusal is an Error naming the category, the record (1-based in the
// block), the item and the value.
//
// Extended items (I048/020, I021/040, I021/090, I062/080) get as many parts
// as `octets` says, or as the last part with a flag set needs; parts beyond
// the fields of the struct are written as zeros.

#include <cstdint>
#include <span>
#include <vector>

#include "wellclear/core/result.hpp"
#include "wellclear/feeds/asterix.hpp"

namespace wellclear::feeds {

/// One record: FSPEC, then the items present in FRN order [P1 record].
Result<std::vector<std::uint8_t>> EncodeAsterixRecord(const AsterixPlot& plot);
Result<std::vector<std::uint8_t>> EncodeAsterixRecord(const AsterixServiceMessage& message);
Result<std::vector<std::uint8_t>> EncodeAsterixRecord(const AsterixAdsbReport& report);
Result<std::vector<std::uint8_t>> EncodeAsterixRecord(const AsterixSystemTrack& track);

/// One data block [P1 block]: CAT, LEN, the records in order. Refused when
/// a record is, when there is no record (LEN 3 is no block a decoder takes)
/// or when the block would exceed LEN's 65535 bytes.
Result<std::vector<std::uint8_t>> EncodeAsterixBlock(std::span<const AsterixPlot> plots);
Result<std::vector<std::uint8_t>> EncodeAsterixBlock(
    std::span<const AsterixServiceMessage> messages);
Result<std::vector<std::uint8_t>> EncodeAsterixBlock(std::span<const AsterixAdsbReport> reports);
Result<std::vector<std::uint8_t>> EncodeAsterixBlock(std::span<const AsterixSystemTrack> tracks);

}  // namespace wellclear::feeds
