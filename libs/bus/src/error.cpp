#include "wellclear/bus/error.hpp"

namespace wellclear::bus {

std::string DdsMessage(const std::string& operation, dds_return_t code) {
  return operation + ": " + dds_strretcode(code) + " (" + std::to_string(code) + ")";
}

DdsError::DdsError(const std::string& operation, dds_return_t code)
    : std::runtime_error(DdsMessage(operation, code)), code_(code) {}

dds_entity_t CheckEntity(dds_entity_t handle, const std::string& operation) {
  if (handle < 0) throw DdsError(operation, handle);
  return handle;
}

void CheckReturn(dds_return_t code, const std::string& operation) {
  if (code < 0) throw DdsError(operation, code);
}

}  // namespace wellclear::bus
