#pragma once

// The dashboard's files (services/conflict_monitor/web/*), embedded into the
// binary at build time by embed_web.cmake so the monitor serves them offline.

#include <span>
#include <string_view>

namespace wellclear::conflict_monitor {

struct WebAsset {
  std::string_view name;          ///< file name, served at "/<name>"
  std::string_view content_type;  ///< by extension
  std::string_view data;
};

/// Every embedded file, by name.
std::span<const WebAsset> WebAssets();

}  // namespace wellclear::conflict_monitor
