#include "agv/action.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace agv {
namespace {

// [-1, 1] -> [lo, hi], clamped.
double to_range(float u, double lo, double hi) {
  const double t = 0.5 * (std::clamp(static_cast<double>(u), -1.0, 1.0) + 1.0);
  return lo + t * (hi - lo);
}
// [-1, 1] -> index 0..count-1, rounded to nearest.
int to_index(float u, int count) {
  const double t = 0.5 * (std::clamp(static_cast<double>(u), -1.0, 1.0) + 1.0);
  return std::clamp(static_cast<int>(std::lround(t * (count - 1))), 0, count - 1);
}
// Inverse maps.
float from_range(double v, double lo, double hi) {
  return hi > lo ? static_cast<float>(2.0 * (v - lo) / (hi - lo) - 1.0) : 0.0f;
}
float from_index(int i, int count) { return count > 1 ? static_cast<float>(2.0 * i / (count - 1) - 1.0) : 0.0f; }

}  // namespace

Status ActionDecodeConfig::validate() const {
  if (!(r_min_lo > 0) || !(r_min_hi >= r_min_lo)) return {StatusCode::invalid_argument, "need 0 < r_min_lo <= r_min_hi"};
  if (!(rho_lo > 1) || !(rho_hi >= rho_lo)) return {StatusCode::invalid_argument, "need 1 < rho_lo <= rho_hi"};
  if (n_choices.empty()) return {StatusCode::invalid_argument, "n_choices is empty"};
  for (int n : n_choices) {
    if (Status s = TentacleFamily{r_min_lo, rho_lo, n}.validate(); !s.ok()) return s;
  }
  if (!(speed > 0) || !std::isfinite(speed)) return {StatusCode::invalid_argument, "speed must be positive"};
  if (!(stop_threshold > -1 && stop_threshold < 1))
    return {StatusCode::invalid_argument, "stop_threshold must be in (-1, 1)"};
  return Status::Ok();
}

std::string ActionDecodeConfig::describe() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "r_min=[%.9g,%.9g];rho=[%.9g,%.9g];stop=%.9g;speed=%.9g;n=", r_min_lo, r_min_hi,
                rho_lo, rho_hi, stop_threshold, speed);
  std::string d = buf;
  for (std::size_t i = 0; i < n_choices.size(); ++i) {
    if (i > 0) d += ',';
    d += std::to_string(n_choices[i]);
  }
  return d;
}

Action decode_action(std::span<const float> out, const ActionDecodeConfig& cfg) {
  Action a;
  const bool has_n = cfg.n_choices.size() > 1;
  const bool finite = std::all_of(out.begin(), out.begin() + cfg.size(), [](float v) { return std::isfinite(v); });
  a.family.r_min = to_range(finite ? out[0] : 0.0f, cfg.r_min_lo, cfg.r_min_hi);
  a.family.rho = to_range(finite ? out[1] : 0.0f, cfg.rho_lo, cfg.rho_hi);
  a.family.n = has_n ? cfg.n_choices[to_index(finite ? out[2] : 0.0f, static_cast<int>(cfg.n_choices.size()))]
                     : cfg.n_choices.front();
  a.k = finite ? to_index(out[has_n ? 3 : 2], a.family.n) : a.family.middle();
  a.stop = !finite || out[cfg.size() - 1] > cfg.stop_threshold;
  a.curvature = a.family.curvature(a.k);
  a.speed = a.stop ? 0.0 : cfg.speed;
  return a;
}

void encode_action(const TentacleFamily& family, int k, bool stop, const ActionDecodeConfig& cfg,
                   std::span<float> out) {
  const bool has_n = cfg.n_choices.size() > 1;
  out[0] = from_range(family.r_min, cfg.r_min_lo, cfg.r_min_hi);
  out[1] = from_range(family.rho, cfg.rho_lo, cfg.rho_hi);
  if (has_n) {
    const auto it = std::find(cfg.n_choices.begin(), cfg.n_choices.end(), family.n);
    out[2] = from_index(static_cast<int>(it - cfg.n_choices.begin()), static_cast<int>(cfg.n_choices.size()));
  }
  out[has_n ? 3 : 2] = from_index(k, family.n);
  out[cfg.size() - 1] = stop ? 1.0f : -1.0f;
}

}  // namespace agv
