#pragma once

// The dashboard's files (services/conflict_monitor/web/*), embedded into the
// binary at build time by embed_web.cmake so the monitor serves them offline.

#include <span>

#include "wellclear/web/http_server.hpp"

namespace wellclear::conflict_monitor {

using WebAsset = web::Asset;

/// Every embedded file, by name.
std::span<const WebAsset> WebAssets();

}  // namespace wellclear::conflict_monitor
