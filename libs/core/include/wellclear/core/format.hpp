#pragma once

#include <sstream>
#include <string>

namespace wellclear {

/// A number as messages show it: shortest of fixed or scientific with six
/// significant digits ("7.5", "0.0001", "1e+06", "nan"), like `ostream <<`.
inline std::string FormatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace wellclear
