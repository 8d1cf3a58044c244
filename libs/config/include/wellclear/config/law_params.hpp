#pragma once

// The law's gains as configuration files carry them (LawParams of
// idl/proto/wellclear/scenario.proto) into avoidance::LawParams.

#include <initializer_list>

#include "wellclear/avoidance/law.hpp"
#include "wellclear/scenario.pb.h"

namespace wellclear::config {

/// Layers applied in order, each overriding the fields it sets; unset fields
/// keep the defaults of DESIGN.md §4.
avoidance::LawParams MergeLaw(std::initializer_list<const LawParams*> layers);

}  // namespace wellclear::config
