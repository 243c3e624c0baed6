#pragma once
// A vehicle's model events (received, rejected, in shadow, promoted, refused,
// rolled back) as the JSON lines `agv vehicle` and `agv drive` print.
#include <nlohmann/json.hpp>

#include "agv/dds/policy_subscriber.hpp"

namespace agv::cli {

nlohmann::json policy_event_json(const dds::PolicyEvent& e);

}  // namespace agv::cli
