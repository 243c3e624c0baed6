#pragma once
// Runs one episode of a policy in an environment and records what happened:
// outcome, first contact, the trajectory, the summed reward terms, and the
// tentacle fan (with each tentacle's exact eq. (4) class) at chosen moments.
#include <optional>
#include <vector>

#include "agv/state_builder.hpp"
#include "policies/policy.hpp"
#include "sim/environment.hpp"

namespace agv::eval {

struct FanSnapshot {
  Pose2 pose;
  std::vector<double> curvatures;
  std::vector<ZoneClass> classes;
  int chosen = -1;
};

// Where everything that moves was after a step (for videos and motion figures).
struct SceneFrame {
  std::vector<Circle> obstacles;
  std::vector<Pose2> agvs;
};

// What the scan left free at a decision (why the AGV drove or stood): the
// free length of D_s along the commanded tentacle and the longest over the
// family, and the nearest return of any sector.
struct FreeView {
  double free_ds = 0.0, best_free_ds = 0.0, nearest = 0.0;  // [m]
};

struct EpisodeRecord {
  sim::Outcome outcome = sim::Outcome::running;
  std::optional<sim::Contact> contact;
  int steps = 0;
  std::vector<Pose2> trajectory;  // start pose, then one pose per step
  std::vector<policies::Command> commands;  // one per step
  std::vector<double> decision_us;          // time of each policy decision
  sim::RewardTerms reward;
  std::vector<FanSnapshot> fans;
  std::vector<float> states;  // every state_every-th state, one after the other
  std::vector<SceneFrame> frames;  // with record_frames: the start, then one per step
  std::vector<FreeView> free_views;  // with record_free_views: one per decision
  // The other AGVs that drive themselves (not blind): how many, how many
  // reached their path end, how many touched anything, and how many of those
  // caused a contact (sim::AgentContact::at_fault), by the end of the fleet's
  // run where there was one.
  int agents_driven = 0, agents_arrived = 0, agents_with_contact = 0, agents_at_fault = 0;
  bool fleet_run = false;  // with EpisodeOptions::fleet
};

struct EpisodeOptions {
  int fan_every = 0;    // record the fan every this many steps (0: never)
  int state_every = 0;  // record the state every this many steps (0: never)
  bool record_frames = false;  // record every mover's position at every step
  bool record_free_views = false;  // record a FreeView at every decision
  // After the ego's success, run the other AGVs on until each has arrived
  // (sim::Environment::step_fleet): whether the whole fleet gets through,
  // not only the ego. The ego's outcome, steps and metrics stay its own.
  bool fleet = false;
};

EpisodeRecord run_episode(sim::Environment& env, policies::Policy& policy, StateBuilder& builder,
                          const EpisodeOptions& opts = {});

}  // namespace agv::eval
