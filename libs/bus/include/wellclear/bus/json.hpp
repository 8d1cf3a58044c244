#pragma once

/// JSON form of the wellclear messages, with the field names of the IDL:
/// what `wellclear-topic echo` prints and `pub` reads, and what web APIs
/// print. Vectors are {"x": .., "y": ..}, 2×2 matrices [[xx, xy], [yx, yy]],
/// enumerators their IDL names ("EN_ROUTE").

#include <nlohmann/json.hpp>

#include "wellclear/core/result.hpp"

namespace wellclear::bus {

/// Every field of `message`, in IDL order. Defined for the seven topic types.
template <typename T>
nlohmann::ordered_json ToJson(const T& message);

/// Builds a message from a JSON object. Absent fields keep their defaults
/// (0, empty, the first enumerator). Strict otherwise: an unknown field or
/// a value of the wrong type is an Error naming the field by its path
/// ("mission.waypoints[1].x: expected a number, got \"a\""). A number field
/// also takes the strings "nan", "inf" and "-inf", so that tests can build
/// the samples validation must reject. Defined for the seven topic types.
template <typename T>
Result<T> FromJson(const nlohmann::json& object);

}  // namespace wellclear::bus
