#include "cli/policy_events.hpp"

namespace agv::cli {

nlohmann::json policy_event_json(const dds::PolicyEvent& e) {
  nlohmann::json j = {{"event", dds::to_string(e.kind)}, {"version", e.version}, {"active_version", e.active_version}, {"model_id", e.model_id}};
  if (e.kind == dds::ModelEventKind::rejected) j["reason"] = dds::to_string(e.reason), j["verify_ms"] = e.verify_ms;
  if (!e.detail.empty()) j["detail"] = e.detail;
  if (e.kind == dds::ModelEventKind::promoted || e.kind == dds::ModelEventKind::refused)
    j["shadow"] = {{"decisions", e.shadow.decisions}, {"stops", e.shadow.candidate_stops}, {"active_stops", e.shadow.active_stops},
                   {"vetoes", e.shadow.candidate_vetoes}, {"active_vetoes", e.shadow.active_vetoes},
                   {"off_path", e.shadow.candidate_off_path}, {"active_off_path", e.shadow.active_off_path}, {"bad_outputs", e.shadow.bad_outputs}};
  return j;
}

}  // namespace agv::cli
