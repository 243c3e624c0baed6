#include "agv/dds/shadow_trial.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace agv::dds {

ShadowTrial::ShadowTrial(std::shared_ptr<const CompiledModel> candidate, std::shared_ptr<const CompiledModel> active,
                         const PlannerConfig& cfg, const ShadowConfig& shadow)
    : cfg_(cfg), shadow_(shadow), candidate_(std::move(candidate)), active_(std::move(active)), out_(cfg.action.size()) {}

ShadowTrial::Choice ShadowTrial::judge(Session& session, std::span<const float> state) {
  Choice c;
  const std::size_t size = static_cast<std::size_t>(session.model().inputs()[0].size());
  input_.assign(size, 0.0f);
  std::copy_n(state.begin(), std::min(size, state.size()), input_.begin());
  if (!session.run(input_, out_).ok()) return {false, true, false, false};
  for (float v : out_) c.ok = c.ok && std::isfinite(v) && v >= -1.0f && v <= 1.0f;
  if (!c.ok) return c;
  const Action a = decode_action(out_, cfg_.action);
  c.stop = a.stop;
  if (a.stop) return c;
  // The reference tentacle nearest the chosen curvature, and its D_s free length.
  const TentacleFamily& ref = cfg_.spec.tentacles;
  int nearest = 0;
  for (int k = 1; k < ref.n; ++k)
    if (std::abs(ref.curvature(k) - a.curvature) < std::abs(ref.curvature(nearest) - a.curvature)) nearest = k;
  const double free = state[cfg_.spec.free_length_offset() + nearest] * cfg_.spec.zones.collision.length;
  c.veto = free < cfg_.shield.braking_distance(a.speed);
  // xi_target: p_target in the body frame / lookahead, after S_o (4) and S_edge (2).
  const double x = state[cfg_.spec.ego_offset() + 6] * cfg_.spec.lookahead, y = state[cfg_.spec.ego_offset() + 7] * cfg_.spec.lookahead;
  const double d2 = x * x + y * y;
  c.off_path = d2 > 1e-6 && std::abs(a.curvature - 2.0 * y / d2) > shadow_.off_path_curvature;
  return c;
}

void ShadowTrial::observe(std::span<const float> state) {
  if (done() || state.size() < static_cast<std::size_t>(cfg_.spec.motion_offset())) return;
  const Choice cand = judge(candidate_, state), act = judge(active_, state);
  ++figures_.decisions;
  figures_.bad_outputs += !cand.ok;
  figures_.candidate_stops += cand.stop, figures_.active_stops += act.stop;
  figures_.candidate_vetoes += cand.veto, figures_.active_vetoes += act.veto;
  figures_.candidate_off_path += cand.off_path, figures_.active_off_path += act.off_path;
}

std::optional<std::string> ShadowTrial::refusal() const {
  const ShadowFigures& f = figures_;
  char buf[192];
  if (f.bad_outputs > 0) return std::string("a non-finite or out-of-range output in shadow");
  if (f.decisions == 0) return std::nullopt;
  const double n = f.decisions;
  if ((f.candidate_stops - f.active_stops) / n > shadow_.max_extra_stop_rate) {
    std::snprintf(buf, sizeof buf, "would stop in %d of %d decisions, the active model in %d", f.candidate_stops, f.decisions, f.active_stops);
    return std::string(buf);
  }
  if ((f.candidate_vetoes - f.active_vetoes) / n > shadow_.max_extra_veto_rate) {
    std::snprintf(buf, sizeof buf, "would be vetoed by the shield in %d of %d decisions, the active model in %d", f.candidate_vetoes,
                  f.decisions, f.active_vetoes);
    return std::string(buf);
  }
  if ((f.candidate_off_path - f.active_off_path) / n > shadow_.max_extra_off_path_rate) {
    std::snprintf(buf, sizeof buf, "would leave the path in %d of %d decisions, the active model in %d", f.candidate_off_path, f.decisions,
                  f.active_off_path);
    return std::string(buf);
  }
  return std::nullopt;
}

}  // namespace agv::dds
