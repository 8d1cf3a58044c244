#include "wellclear/config/law_params.hpp"

namespace wellclear::config {

avoidance::LawParams MergeLaw(std::initializer_list<const LawParams*> layers) {
  avoidance::LawParams out;
  auto set = [](bool has, double value, double& into) {
    if (has) into = value;
  };
  for (const LawParams* layer : layers) {
    set(layer->has_k1(), layer->k1(), out.k1);
    set(layer->has_k2(), layer->k2(), out.k2);
    set(layer->has_epsilon(), layer->epsilon(), out.epsilon);
    set(layer->has_epsilon_s(), layer->epsilon_s(), out.epsilon_s);
    set(layer->has_gamma(), layer->gamma(), out.gamma);
    set(layer->has_closing_speed_tau_s(), layer->closing_speed_tau_s(), out.closing_speed_tau_s);
    set(layer->has_overtaking_gain(), layer->overtaking_gain(), out.overtaking_gain);
    set(layer->has_look_ahead_s(), layer->look_ahead_s(), out.look_ahead_s);
    set(layer->has_vo_filter_horizon_s(), layer->vo_filter_horizon_s(), out.vo_filter_horizon_s);
    set(layer->has_vo_filter_speed_ratio(), layer->vo_filter_speed_ratio(),
        out.vo_filter_speed_ratio);
  }
  return out;
}

}  // namespace wellclear::config
