#include "agv/dds/vehicle_status_reader.hpp"

#include "agv/dds/topics.hpp"

namespace agv::dds {
Result<VehicleStatusReader> VehicleStatusReader::open(dds_domainid_t domain) {
  VehicleStatusReader r;
  AGV_ASSIGN_OR_RETURN(r.participant_, make_participant(domain));
  AGV_ASSIGN_OR_RETURN(r.reader_, open_endpoint(r.participant_, &agv_msg_VehicleStatus_desc, kVehicleTopic, TopicKind::latest_state, Role::reader));
  return r;
}

const std::map<std::string, VehicleStatus>& VehicleStatusReader::poll() {
  take_each<agv_msg_VehicleStatus>(reader_.entity, [this](const agv_msg_VehicleStatus& s) {
    VehicleStatus v{wire_text(s.vehicle_id), s.model_version, s.shadow_version, s.accepted, s.rejected, s.promoted, s.refused, s.rolled_back,
                    wire_text(s.last_event), s.last_event_version, wire_text(s.last_rejection_reason), wire_text(s.last_rejection_detail)};
    latest_[v.vehicle_id] = std::move(v);
  });
  return latest_;
}

}  // namespace agv::dds
