#include "cli/json_out.hpp"

namespace agv::cli {

nlohmann::json to_json(const sim::RewardTerms& r) {
  return {{"tangent", r.tangent}, {"normal", r.normal}, {"collision", r.collision}, {"zone", r.zone}, {"wait", r.wait}, {"lateral", r.lateral}, {"total", r.total()}};
}

nlohmann::json to_json(const eval::EpisodeRecord& rec, bool with_trajectory) {
  nlohmann::json j;
  j["outcome"] = sim::to_string(rec.outcome);
  if (rec.contact)
    j["collision"] = {{"with", rec.contact->with}, {"x", rec.contact->at.x}, {"y", rec.contact->at.y}, {"ego_at_fault", rec.contact->ego_at_fault}};
  j["steps"] = rec.steps;
  if (with_trajectory) {
    nlohmann::json traj = nlohmann::json::array();
    for (const Pose2& p : rec.trajectory) traj.push_back({p.x, p.y, p.theta});
    j["trajectory"] = std::move(traj);
  }
  j["reward"] = to_json(rec.reward);
  return j;
}

}  // namespace agv::cli
