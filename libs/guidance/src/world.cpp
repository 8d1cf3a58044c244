#include "wellclear/guidance/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "wellclear/avoidance/functions.hpp"

namespace wellclear::guidance {

double LargestEigenvalue(const Mat2& p) {
  const double mean = 0.5 * (p(0, 0) + p(1, 1));
  const double half_diff = 0.5 * (p(0, 0) - p(1, 1));
  const double off = 0.5 * (p(0, 1) + p(1, 0));
  return std::max(0.0, mean + std::sqrt(half_diff * half_diff + off * off));
}

void World::Begin(StampNs now_ns, const WorldOptions& options) {
  now_ns_ = now_ns;
  options_ = options;
  plain_.obstacles.clear();
  plain_.vertical.clear();
  vehicles_.clear();
  any_bounded_obstacle_ = false;
  plain_max_radius_m_ = plain_max_speed_sq_ = 0.0;
  combined_used_ = 0;
  max_vehicle_radius_m_ = 0.0;
  max_vehicle_speed_mps_ = 0.0;
}

void World::Finish(const Readers& readers) {
  plain_.combined = false;
  if (options_.index) {
    if (!(readers.max_avoidance_radius_m > 0.0) || !(readers.min_gain_l > 0.0)) {
      throw std::invalid_argument("World: an indexed view needs the readers' r_a and l (> 0)");
    }
    points_.clear();
    for (const Vehicle& v : vehicles_) {
      if (!(v.gain_l > 0.0)) throw std::invalid_argument("World: an indexed vehicle needs its l");
      points_.push_back(v.filtered_position);
    }
    vehicle_grid_.Build(points_, readers.max_avoidance_radius_m + max_vehicle_radius_m_);
  }
  plain_.max_radius_m = plain_max_radius_m_;
  plain_.max_speed_mps = std::sqrt(plain_max_speed_sq_);
  if (options_.index) Index(plain_, readers);
  // Combined obstacles depend only on the grouping reader's r_a; one
  // obstacle is a group of one, itself.
  if (!CombinesAny()) return;
  for (const ReaderView& reader : readers.views) {
    const ReaderView view = Normalised(reader);
    const auto formed = combined_.begin() + static_cast<std::ptrdiff_t>(combined_used_);
    if (std::find_if(combined_.begin(), formed,
                     [&](const ObstacleSet& s) { return s.view == view; }) != formed) {
      continue;
    }
    if (combined_used_ == combined_.size()) combined_.emplace_back();
    ObstacleSet& set = combined_[combined_used_++];
    set.view = view;
    set.combined = true;
    set.vertical.clear();
    std::span<const Obstacle> members = plain_.obstacles;
    if (view.avoidance.bounded()) {
      // Only the obstacles in this band's set are grouped.
      in_band_.clear();
      for (std::size_t k = 0; k < plain_.obstacles.size(); ++k) {
        if (VerticallyOverlap(view.avoidance, plain_.vertical[k]))
          in_band_.push_back(plain_.obstacles[k]);
      }
      members = in_band_;
    }
    avoidance::CombineParallelObstacles(
        members,
        {view.avoidance_radius_m, options_.combine_velocity_tolerance_mps,
         options_.combine_with_grid},
        set.workspace, set.obstacles);
    Bound(set);
    if (options_.index) Index(set, readers);
  }
}

void World::Bound(ObstacleSet& set) {
  double radius = 0.0, speed_sq = 0.0;
  for (const Obstacle& o : set.obstacles) {
    radius = std::max(radius, o.radius_m);
    speed_sq = std::max(speed_sq, o.velocity.squaredNorm());
  }
  set.max_radius_m = radius;
  set.max_speed_mps = std::sqrt(speed_sq);
}

void World::Index(ObstacleSet& set, const Readers& readers) {
  points_.clear();
  for (const Obstacle& o : set.obstacles) points_.push_back(o.position);
  set.grid.Build(points_, readers.max_avoidance_radius_m + set.max_radius_m +
                              set.max_speed_mps / readers.min_gain_l);
}

const ObstacleSet& World::Combined(const ReaderView& view) const {
  for (std::size_t k = 0; k < combined_used_; ++k) {
    if (combined_[k].view == view) return combined_[k];
  }
  throw std::invalid_argument("World: no combined set was formed for this r_a and band");
}

}  // namespace wellclear::guidance
