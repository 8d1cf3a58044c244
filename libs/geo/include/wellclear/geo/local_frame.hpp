#pragma once

// The local tangent plane of DESIGN.md §2: east/north/up metres around a
// geodetic origin, on WGS-84, with GeographicLib's LocalCartesian. Only the
// edges (feeds, map displays) convert; everything inside is local metres.

#include <memory>

#include "wellclear/core/vec2.hpp"

namespace wellclear::geo {

struct Geodetic {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;  ///< above the WGS-84 ellipsoid
};

struct LocalPoint {
  double east_m = 0.0;
  double north_m = 0.0;
  double up_m = 0.0;
  [[nodiscard]] Vec2 horizontal() const { return {east_m, north_m}; }
};

class LocalFrame {
 public:
  /// Precondition (std::invalid_argument): |latitude| ≤ 90, finite values.
  explicit LocalFrame(const Geodetic& origin);
  ~LocalFrame();
  LocalFrame(LocalFrame&&) noexcept;
  LocalFrame& operator=(LocalFrame&&) noexcept;

  [[nodiscard]] LocalPoint ToLocal(const Geodetic& point) const;
  [[nodiscard]] Geodetic ToGeodetic(const LocalPoint& point) const;
  [[nodiscard]] const Geodetic& origin() const { return origin_; }

 private:
  struct Impl;
  Geodetic origin_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wellclear::geo
