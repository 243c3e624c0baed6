#include "agv/dds/model_rollout.hpp"

#include <cstdio>

namespace agv::dds {

const char* to_string(ModelEventKind k) {
  switch (k) {
    case ModelEventKind::rejected: return "model_rejected";
    case ModelEventKind::shadow: return "model_shadow";
    case ModelEventKind::promoted: return "model_promoted";
    case ModelEventKind::refused: return "model_refused";
    case ModelEventKind::superseded: return "model_superseded";
    case ModelEventKind::rolled_back: return "model_rolled_back";
  }
  return "unknown";
}

ModelRollout::ModelRollout(ModelSlot& slot, std::shared_ptr<const CompiledModel> initial, std::uint64_t initial_version,
                           const PlannerConfig& cfg, const RolloutConfig& rollout)
    : slot_(slot),
      cfg_(cfg),
      rollout_(rollout),
      stride_(static_cast<std::size_t>(cfg.spec.with_version(StateSpec::kLatestVersion).size())),
      ring_(kRing * stride_),
      active_model_(std::move(initial)),
      highest_(initial_version),
      active_version_(initial_version) {}

void ModelRollout::observe(const Decision& d, std::span<const float> state, bool contact) {
  decisions_.fetch_add(1, std::memory_order_relaxed);
  if (d.shield_intervened) interventions_.fetch_add(1, std::memory_order_relaxed);
  if (d.stop) stops_.fetch_add(1, std::memory_order_relaxed);
  if (contact) contacts_.fetch_add(1, std::memory_order_relaxed);
  if (!trial_open_.load(std::memory_order_acquire) || !d.status.ok()) return;
  if (state.size() > stride_) return;
  const std::uint64_t head = ring_head_.load(std::memory_order_relaxed);
  if (head - ring_tail_.load(std::memory_order_acquire) >= kRing) return;  // the poller is behind: skip this state
  float* slot = ring_.data() + (head % kRing) * stride_;
  std::fill(std::copy(state.begin(), state.end(), slot), slot + stride_, 0.0f);
  ring_head_.store(head + 1, std::memory_order_release);
}

ModelRollout::Counters ModelRollout::counters() const {
  return {decisions_.load(), interventions_.load(), stops_.load(), contacts_.load()};
}

void ModelRollout::emit(RolloutEvent e) {
  e.active_version = active_version_.load();
  if (listener_) listener_(e);
}

void ModelRollout::offer(std::unique_ptr<SlotEntry> candidate) {
  if (!candidate) return;
  const std::uint64_t version = candidate->model_version;
  highest_.store(std::max(highest_.load(), version));
  if (candidate_) {
    emit({ModelEventKind::superseded, candidate_->model_version, 0, "version " + std::to_string(version) + " arrived during its trial", {}});
    trial_open_.store(false);
    trial_.reset();
    candidate_.reset();
  }
  if (rollout_.shadow.decisions <= 0) {
    promote(std::move(candidate), {});
    return;
  }
  trial_.emplace(candidate->model, active_model_, cfg_, rollout_.shadow);
  candidate_ = std::move(candidate);
  shadow_version_.store(version);
  ring_tail_.store(ring_head_.load());  // states from before the trial are not its
  trial_open_.store(true, std::memory_order_release);
  emit({ModelEventKind::shadow, version, 0, "in shadow for " + std::to_string(rollout_.shadow.decisions) + " decisions", {}});
}

void ModelRollout::drain_states() {
  std::uint64_t tail = ring_tail_.load(std::memory_order_relaxed);
  const std::uint64_t head = ring_head_.load(std::memory_order_acquire);
  for (; tail < head; ++tail) {
    if (trial_) trial_->observe(std::span<const float>(ring_.data() + (tail % kRing) * stride_, stride_));
    ring_tail_.store(tail + 1, std::memory_order_release);
  }
}

void ModelRollout::poll() {
  drain_states();
  if (trial_ && trial_->done()) {
    trial_open_.store(false);
    const ShadowFigures f = trial_->figures();
    const auto why = trial_->refusal();
    trial_.reset();
    shadow_version_.store(0);
    std::unique_ptr<SlotEntry> c = std::move(candidate_);
    if (why) {
      refused_.fetch_add(1);
      emit({ModelEventKind::refused, c->model_version, 0, *why, f});
    } else {
      promote(std::move(c), f);
    }
  }
  check_probation();
}

void ModelRollout::promote(std::unique_ptr<SlotEntry> entry, const ShadowFigures& figures) {
  const Counters now = counters();
  Probation p;
  p.version = entry->model_version;
  p.previous = active_model_;
  p.previous_version = active_version_.load();
  p.at_start = now;
  p.baseline = {now.decisions - at_last_promotion_.decisions, now.interventions - at_last_promotion_.interventions,
                now.stops - at_last_promotion_.stops, now.contacts - at_last_promotion_.contacts};
  at_last_promotion_ = now;
  active_model_ = entry->model;
  active_version_.store(entry->model_version);
  const std::uint64_t version = entry->model_version;
  slot_.publish(std::move(entry));
  promoted_.fetch_add(1);
  if (rollout_.probation.decisions > 0) probation_ = std::move(p);
  else probation_.reset();
  char buf[160];
  std::snprintf(buf, sizeof buf, "shadow: %d decisions, stops %d (active %d), vetoes %d (active %d)", figures.decisions,
                figures.candidate_stops, figures.active_stops, figures.candidate_vetoes, figures.active_vetoes);
  emit({ModelEventKind::promoted, version, 0, buf, figures});
}

void ModelRollout::check_probation() {
  if (!probation_) return;
  const ProbationConfig& pc = rollout_.probation;
  const Counters now = counters();
  const Probation& p = *probation_;
  const double n = static_cast<double>(now.decisions - p.at_start.decisions);
  const double base_n = std::max<double>(1.0, static_cast<double>(p.baseline.decisions));
  auto rate = [&](std::uint64_t Counters::*field) { return n > 0 ? static_cast<double>(now.*field - p.at_start.*field) / n : 0.0; };
  auto base = [&](std::uint64_t Counters::*field) { return static_cast<double>(p.baseline.*field) / base_n; };
  const double contacts = static_cast<double>(now.contacts - p.at_start.contacts);
  char why[192] = "";
  if (contacts > base(&Counters::contacts) * pc.decisions + pc.max_extra_contacts)
    std::snprintf(why, sizeof why, "%.0f contact(s) in %.0f decisions, the previous model %.3g per decision", contacts, n,
                  base(&Counters::contacts));
  else if (n >= pc.decisions && rate(&Counters::interventions) > base(&Counters::interventions) + pc.max_extra_intervention_rate)
    std::snprintf(why, sizeof why, "shield interventions in %.0f%% of %.0f decisions, the previous model %.0f%%",
                  100 * rate(&Counters::interventions), n, 100 * base(&Counters::interventions));
  else if (n >= pc.decisions && rate(&Counters::stops) > base(&Counters::stops) + pc.max_extra_stop_rate)
    std::snprintf(why, sizeof why, "stops in %.0f%% of %.0f decisions, the previous model %.0f%%", 100 * rate(&Counters::stops), n,
                  100 * base(&Counters::stops));
  if (why[0] == '\0') {
    if (n >= pc.decisions) probation_.reset();  // passed
    return;
  }
  auto planner = Planner::create(p.previous, cfg_);
  if (!planner.ok()) return;  // cannot happen: the previous model drove
  const std::uint64_t bad = p.version, previous_version = p.previous_version;
  active_model_ = p.previous;
  active_version_.store(previous_version);
  slot_.publish(std::make_unique<SlotEntry>(SlotEntry{previous_version, p.previous, std::move(planner).value(), 0}));
  at_last_promotion_ = now;
  probation_.reset();
  rolled_back_.fetch_add(1);
  emit({ModelEventKind::rolled_back, bad, 0, why, {}});
}

}  // namespace agv::dds
