#pragma once
// Vehicles' statuses on agv/vehicle (transient-local, the latest per
// vehicle): what `agv push` waits for, `agv fleet` shows and the trainer
// reports. The wire struct as a value type, its strings bounded and decoded.
#include <cstdint>
#include <map>
#include <string>

#include "agv/dds/dds_entity.hpp"
#include "agv/status.hpp"

namespace agv::dds {

struct VehicleStatus {
  std::string vehicle_id;
  std::uint64_t model_version = 0, shadow_version = 0;
  std::uint64_t accepted = 0, rejected = 0, promoted = 0, refused = 0, rolled_back = 0;
  std::string last_event;
  std::uint64_t last_event_version = 0;
  std::string last_reason, last_detail;
};

class VehicleStatusReader {
 public:
  static Result<VehicleStatusReader> open(dds_domainid_t domain);
  // Takes what arrived; returns the latest status of every vehicle seen.
  const std::map<std::string, VehicleStatus>& poll();

 private:
  Entity participant_;
  Endpoint reader_;
  std::map<std::string, VehicleStatus> latest_;
};

}  // namespace agv::dds
