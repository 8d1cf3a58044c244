#include "loopback_env.hpp"

#include <cstdlib>
#include <string>

namespace wellclear::bus::testing {
namespace {

// Runs before main, hence before any participant exists: whatever the shell
// had, this binary's participants use deploy/cyclonedds/loopback.xml.
[[maybe_unused]] const bool kLoopbackConfigured = [] {
  return setenv("CYCLONEDDS_URI", "file://" WELLCLEAR_LOOPBACK_XML, 1) == 0;
}();

}  // namespace

dds_domainid_t TestDomain() {
  const char* text = std::getenv("WELLCLEAR_TEST_DOMAIN");
  return text != nullptr ? static_cast<dds_domainid_t>(std::stoul(text)) : 42;
}

}  // namespace wellclear::bus::testing
