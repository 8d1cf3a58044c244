#include "wellclear/geo/local_frame.hpp"

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wellclear::geo {

struct LocalFrame::Impl {
  GeographicLib::LocalCartesian projection;
};

LocalFrame::LocalFrame(const Geodetic& origin) : origin_(origin) {
  if (!std::isfinite(origin.latitude_deg) || !std::isfinite(origin.longitude_deg) ||
      !std::isfinite(origin.height_m) || std::abs(origin.latitude_deg) > 90.0) {
    throw std::invalid_argument(
        "LocalFrame: origin latitude " + std::to_string(origin.latitude_deg) + ", longitude " +
        std::to_string(origin.longitude_deg) + ": not a point on the earth");
  }
  impl_ = std::make_unique<Impl>(
      Impl{GeographicLib::LocalCartesian(origin.latitude_deg, origin.longitude_deg, origin.height_m,
                                         GeographicLib::Geocentric::WGS84())});
}

LocalFrame::~LocalFrame() = default;
LocalFrame::LocalFrame(LocalFrame&&) noexcept = default;
LocalFrame& LocalFrame::operator=(LocalFrame&&) noexcept = default;

LocalPoint LocalFrame::ToLocal(const Geodetic& point) const {
  LocalPoint out;
  impl_->projection.Forward(point.latitude_deg, point.longitude_deg, point.height_m, out.east_m,
                            out.north_m, out.up_m);
  return out;
}

Geodetic LocalFrame::ToGeodetic(const LocalPoint& point) const {
  Geodetic out;
  impl_->projection.Reverse(point.east_m, point.north_m, point.up_m, out.latitude_deg,
                            out.longitude_deg, out.height_m);
  return out;
}

}  // namespace wellclear::geo
