#pragma once

// DDS tests run on the loopback configuration only (DESIGN.md §3, network
// rule) and on a domain of their own, so that two test binaries running at
// once do not see each other's samples.

#include <dds/dds.h>

#include <string>

namespace wellclear::bus::testing {

/// WELLCLEAR_TEST_DOMAIN if set (ctest sets it per test), else 42.
dds_domainid_t TestDomain();

/// TestDomain() as a command-line argument ("--domain", Domain()).
inline std::string Domain() { return std::to_string(TestDomain()); }

}  // namespace wellclear::bus::testing
