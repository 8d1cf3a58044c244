#pragma once
// Transitional: AgentCore now lives in libs/guidance. Removed once every
// includer names wellclear/guidance/agent_core.hpp.
#include "wellclear/guidance/agent_core.hpp"

namespace wellclear::agent {
using guidance::AgentCore;
using guidance::AgentEvent;
using guidance::AgentSettings;
using guidance::LargestEigenvalue;
using guidance::ObstacleInUse;
using guidance::TickResult;
}  // namespace wellclear::agent
