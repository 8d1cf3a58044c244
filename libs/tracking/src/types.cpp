#include "wellclear/tracking/types.hpp"

namespace wellclear::tracking {

const char* TrackSourceName(TrackSource source) {
  switch (source) {
    case TrackSource::kRadar:
      return "RADAR";
    case TrackSource::kAdsb:
      return "ADSB";
    case TrackSource::kRemoteId:
      return "REMOTE_ID";
    case TrackSource::kFused:
      return "FUSED";
    case TrackSource::kSimulated:
      return "SIMULATED";
  }
  return "UNKNOWN";
}

const char* TrackStatusName(TrackStatus status) {
  switch (status) {
    case TrackStatus::kTentative:
      return "TENTATIVE";
    case TrackStatus::kConfirmed:
      return "CONFIRMED";
    case TrackStatus::kCoasting:
      return "COASTING";
    case TrackStatus::kDeleted:
      return "DELETED";
  }
  return "UNKNOWN";
}

}  // namespace wellclear::tracking
