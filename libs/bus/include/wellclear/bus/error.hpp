#pragma once

#include <dds/dds.h>

#include <stdexcept>
#include <string>

namespace wellclear::bus {

/// The one exception libs/bus throws: creating a DDS entity failed. Carries
/// Cyclone's return code; what() names the operation and `dds_strretcode`.
class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& operation, dds_return_t code);

  [[nodiscard]] dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

/// "operation: <dds_strretcode(code)> (code)".
std::string DdsMessage(const std::string& operation, dds_return_t code);

/// Returns `handle` if it is a valid entity, else throws DdsError.
dds_entity_t CheckEntity(dds_entity_t handle, const std::string& operation);

/// Throws DdsError when `code` is negative.
void CheckReturn(dds_return_t code, const std::string& operation);

}  // namespace wellclear::bus
