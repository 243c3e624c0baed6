#pragma once
// What happens to a verified model on a vehicle, between the subscriber and
// the model slot:
//
//   verified --offer--> shadow (ShadowTrial on live states) --> promoted --> probation
//                          |                                                   |
//                          +--> refused (with its figures)      rolled back <--+
//
// Shadow: the candidate runs beside the active model on the states the
// control thread builds, off that thread, and is promoted only if it passes
// (shadow_trial.hpp). Probation: for `probation_decisions` decisions after a
// promotion, the rates of shield interventions, stops and contacts are
// compared with those of the model before it (over its whole time in use); if
// one rises beyond its threshold the vehicle returns to the previous model,
// kept in memory, and reports it. A rolled-back or refused version is never
// taken again: versions at or below the highest one offered are downgrades.
//
// Threads: observe() is the control thread's (after each decision: no lock,
// no allocation; a state is copied into a fixed ring only while a trial
// runs). offer() and poll() run on one other thread (the subscriber's);
// events are reported from there.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "agv/dds/model_slot.hpp"
#include "agv/dds/shadow_trial.hpp"

namespace agv::dds {

struct ProbationConfig {
  int decisions = 300;                 // window after a promotion (30 s at 10 Hz); 0: no probation
  double max_extra_intervention_rate = 0.15;  // shield interventions, above the previous model's rate
  double max_extra_stop_rate = 0.15;
  int max_extra_contacts = 0;          // contacts in the window beyond the previous model's rate times the window
};

struct RolloutConfig {
  ShadowConfig shadow;
  ProbationConfig probation;
};

// What happened to a pushed model; `rejected` is the verifier's (policy_verifier.hpp), the rest the rollout's.
enum class ModelEventKind { rejected, shadow, promoted, refused, superseded, rolled_back };
const char* to_string(ModelEventKind k);

struct RolloutEvent {
  ModelEventKind kind = ModelEventKind::shadow;
  std::uint64_t version = 0;       // the model concerned
  std::uint64_t active_version = 0;  // in use after the event
  std::string detail;              // why (refused, rolled back), or the figures
  ShadowFigures shadow;            // promoted / refused
};

class ModelRollout {
 public:
  // `cfg` is the vehicle's planner configuration (a rollback builds a new
  // Planner for the previous model with it).
  ModelRollout(ModelSlot& slot, std::shared_ptr<const CompiledModel> initial, std::uint64_t initial_version, const PlannerConfig& cfg,
               const RolloutConfig& rollout);

  ModelSlot& slot() { return slot_; }
  void set_listener(std::function<void(const RolloutEvent&)> listener) { listener_ = std::move(listener); }

  // Control thread, after each decision with the planner's last state.
  void observe(const Decision& d, std::span<const float> state, bool contact);

  // Subscriber thread.
  void offer(std::unique_ptr<SlotEntry> candidate);
  void poll();
  std::uint64_t highest_version() const { return highest_.load(); }  // refuse at or below this
  std::uint64_t active_version() const { return active_version_.load(); }
  std::uint64_t shadow_version() const { return shadow_version_.load(); }  // 0: none
  std::uint64_t promoted() const { return promoted_.load(); }
  std::uint64_t refused() const { return refused_.load(); }
  std::uint64_t rolled_back() const { return rolled_back_.load(); }

 private:
  struct Counters {
    std::uint64_t decisions = 0, interventions = 0, stops = 0, contacts = 0;
  };
  Counters counters() const;
  void emit(RolloutEvent e);
  void promote(std::unique_ptr<SlotEntry> entry, const ShadowFigures& figures);
  void check_probation();
  void drain_states();

  ModelSlot& slot_;
  PlannerConfig cfg_;
  RolloutConfig rollout_;
  std::function<void(const RolloutEvent&)> listener_;

  // Control thread -> poller: counters, and a single-producer ring of states.
  std::atomic<std::uint64_t> decisions_{0}, interventions_{0}, stops_{0}, contacts_{0};
  std::atomic<bool> trial_open_{false};
  static constexpr std::size_t kRing = 64;
  std::size_t stride_;  // the largest state of any version; shorter states are zero-filled
  std::vector<float> ring_;
  std::atomic<std::uint64_t> ring_head_{0}, ring_tail_{0};

  // Poller thread only.
  std::shared_ptr<const CompiledModel> active_model_;
  std::unique_ptr<SlotEntry> candidate_;
  std::optional<ShadowTrial> trial_;
  struct Probation {
    std::uint64_t version = 0;
    std::shared_ptr<const CompiledModel> previous;
    std::uint64_t previous_version = 0;
    Counters at_start, baseline;  // counters at promotion; the previous model's totals over its time in use
  };
  std::optional<Probation> probation_;
  Counters at_last_promotion_;

  std::atomic<std::uint64_t> highest_, active_version_, shadow_version_{0}, promoted_{0}, refused_{0}, rolled_back_{0};
};

}  // namespace agv::dds
