#pragma once
// One simulated episode: the aisle and its global path, static and moving
// obstacles, other AGVs, and the controlled AGV. 10 Hz steps (Table 2).
//
// An environment is a value: cheap to move, no threads, deterministic given
// the scenario and its seed. A worker thread owns many of them.
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "agv/global_path.hpp"
#include "agv/state_spec.hpp"
#include "agv/zone_class.hpp"
#include "agv/zones.hpp"
#include "sim/agent_driver.hpp"
#include "sim/footprint.hpp"
#include "sim/laser_scanner.hpp"
#include "sim/path_smoother.hpp"
#include "sim/reward.hpp"
#include "sim/scenario.hpp"

namespace agv::sim {

struct EnvConfig {
  double dt = 0.1;            // [s], 10 Hz
  double speed = 0.5;         // cruise speed v [m/s], for the reward scale and the timeout
  Footprint body;             // D_r, 0.6 m x 0.4 m
  LaserConfig laser;
  double range_noise = 0.01;  // [m], per beam
  ZoneConfig zones;
  RewardConfig reward;
  SmootherConfig smoother;
  double path_spacing = 0.05;  // densification before smoothing [m]
  double timeout_factor = 3.0; // max steps = factor * goal_distance / (v dt)
  double other_agv_lookahead = 1.0;  // pure pursuit for the other AGVs [m]
  int state_version = 1;             // of the state a policy trained here sees (StateSpec::version)
};

// The state spec that matches a simulator configuration (same laser, zones
// and speed), with the default reference tentacles: what a policy trained or
// judged in this simulator is built for.
StateSpec state_spec_for(const EnvConfig& cfg);

enum class Outcome { running, success, collision, edge, timeout };
const char* to_string(Outcome o);

struct Contact {
  enum class Kind { obstacle, agv, edge, wall };  // wall: of the scenario's map
  Kind kind = Kind::obstacle;
  int index = -1;    // which obstacle or AGV (-1 for an edge or a wall)
  std::string with;  // the same, for people: "obstacle 0", "agv 1", "edge", "wall"
  Vec2 at;           // the AGV centre at the first contact
  // The ego's doing, unless it stood still or was moving away from what hit
  // it (a person walking into a waiting AGV is not the AGV's collision).
  bool ego_at_fault = true;
  // Where what it met lay, seen from the ego at the first contact: its
  // centre (an obstacle, an AGV) or its nearest point (an edge, a wall), as a
  // bearing from the ego's heading [rad, (-pi, pi], left > 0]; and the speed
  // the ego drove in that step [m/s, < 0 backing]. What a failure analysis
  // asks first: hit from behind while waiting, or driven into head-on.
  double bearing = 0.0;
  double ego_speed = 0.0;
};

struct StepResult {
  RewardTerms reward;
  Outcome outcome = Outcome::running;
  ZoneClass zone = ZoneClass::clear;  // eq. (4) class of the chosen tentacle
};

// A round obstacle, where it is now and how it moves.
struct MovingCircle {
  Circle circle;
  ObstacleMotion motion;
  Vec2 start;  // where it was at the episode's start
  double waited = 0.0;  // [s] a yielding mover stood for an AGV: its motion runs this much later
};

// Another AGV: blind (pure pursuit along its path) unless it has a driver.
struct OtherAgv {
  Pose2 pose;
  GlobalPath path;
  double speed;                          // its cruise speed
  std::shared_ptr<AgentDriver> driver;   // null: blind
  double speed_now = 0.0;                // what it drove in the last step
  Vec2 before{};                         // where it was before the last step
  bool halted = false;                   // a driven AGV stops for good after a contact
  bool touching = false;                 // in contact with something now (contacts are recorded as they begin)
  bool arrived = false;                  // a driven AGV within kArrivalTolerance of its path end: it parks there
};

inline constexpr double kArrivalTolerance = 0.3;  // [m] of path arc length short of the end

// A contact of another AGV (the ego's own contact is Environment::contact()).
struct AgentContact {
  int agv = -1;
  Contact::Kind kind = Contact::Kind::obstacle;  // obstacle, agv, edge or wall
  int index = -1;
  int step = 0;
  Vec2 at;
  // It caused the contact: it was moving towards what it met (as the ego's
  // Contact::ego_at_fault; static obstacles, edges and walls never move).
  // Not: standing, or moving away, it was hit by a mover that does not yield.
  bool at_fault = true;
};

class Environment {
 public:
  static Result<Environment> create(const Scenario& scenario, const EnvConfig& cfg);

  const EnvConfig& config() const { return cfg_; }
  const GlobalPath& path() const { return path_; }
  // The scenario's map, if it has one: then its walls are physical and the
  // aisle edges are only the lane the planner is given.
  const maps::MapWorld* map() const { return map_.get(); }
  const Pose2& pose() const { return pose_; }
  double speed() const { return speed_; }
  double goal_s() const { return goal_s_; }
  int steps() const { return steps_; }
  double time_s() const { return cfg_.dt * steps_; }  // simulated time: the stamp of this step's scan
  int max_steps() const { return max_steps_; }
  Outcome outcome() const { return outcome_; }
  const std::optional<Contact>& contact() const { return contact_; }
  std::span<const MovingCircle> obstacles() const { return obstacles_; }
  std::span<const OtherAgv> other_agvs() const { return agvs_; }
  // Every contact another AGV had, in order.
  std::span<const AgentContact> agent_contacts() const { return agent_contacts_; }
  // Drives AGV `i` with `driver` from now on (its own laser, under its safety stop).
  void set_driver(std::size_t i, std::shared_ptr<AgentDriver> driver);

  // The laser scan at the current pose (spec: config().laser.beams ranges).
  void scan(std::span<float> ranges);
  // Exact eq. (4) contacts of a tentacle of `curvature` from the current pose,
  // against the true obstacles, other AGVs and aisle edges.
  ZoneContacts zone_contacts(double curvature) const;
  // Drive one step along `curvature` at `speed` (0 = stop, < 0 = backing up:
  // under the ego's rear safety field, as every AGV here reverses).
  StepResult step(double curvature, double speed);

  // The fleet's run, after the ego has succeeded (agv eval --fleet): the ego
  // has left the aisle, and so does every driven AGV once it arrives at its
  // path end (it drives on out of the aisle, no longer in anyone's way).
  // Moves everything else one step; false (and nothing moved) once every
  // driven AGV has arrived or stopped for good after a contact, when the ego
  // has not succeeded, or after fleet_max_steps().
  bool step_fleet();
  // Steps from the start the fleet's run may last: the ego's limit, or the
  // longest driven AGV's path at the ego's timeout factor if that is longer.
  int fleet_max_steps() const;

 private:
  Environment(const EnvConfig& cfg, GlobalPath path) : cfg_(cfg), path_(std::move(path)), scanner_(cfg.laser, cfg.range_noise) {}
  void move_others();
  bool near_an_agv(const Circle& c) const;
  // Whether AGV `a` (the ego: ego_present()) is still in the world: all are,
  // but in the fleet's run (step_fleet) those that arrived have left.
  bool present(const OtherAgv& a) const { return !(fleet_run_ && a.arrived); }
  bool ego_present() const { return !fleet_run_; }
  DriveCommand drive_agent(std::size_t i);
  static constexpr int kEgo = -1;
  bool rear_field_blocked(int agv, double distance) const;  // agv: an index into agvs_, or kEgo
  void record_agent_contacts();
  void gather_geometry();
  // The walls an AGV at `p` can see or touch: the aisle edges, or the map's
  // walls within `radius` (the laser's range for seeing, the body's for touching),
  // appended to `out`; returns the appended part.
  std::span<const Segment> walls_near(Vec2 p, double radius, std::vector<Segment>& out) const;
  bool completed(const Pose2& before) const;

  EnvConfig cfg_;
  GlobalPath path_;
  LaserScanner scanner_;
  Rng rng_;
  std::vector<MovingCircle> obstacles_;
  std::vector<OtherAgv> agvs_;
  Pose2 pose_;
  double speed_ = 0.0;
  double goal_s_ = 0.0;
  int steps_ = 0;
  int max_steps_ = 0;
  Outcome outcome_ = Outcome::running;
  bool fleet_run_ = false;  // step_fleet() has begun: the ego has left
  std::optional<Contact> contact_;
  std::vector<AgentContact> agent_contacts_;
  ProtectiveField field_;
  std::shared_ptr<const maps::MapWorld> map_;
  // Scratch, rebuilt after every move: obstacles as circles, and segments
  // (the walls first, then the other AGVs' sides).
  std::vector<Circle> circles_;
  std::vector<Segment> segments_;
  std::size_t wall_count_ = 0;  // of segments_
  mutable std::vector<std::uint32_t> wall_ids_;
};

// Densify + CHOLMOD-smooth a scenario path into a GlobalPath.
Result<GlobalPath> build_global_path(const std::vector<PathItem>& items, double aisle_width, const EnvConfig& cfg);

}  // namespace agv::sim
