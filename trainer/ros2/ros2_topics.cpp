#include "ros2/ros2_topics.hpp"

namespace agv::ros2 {

Result<dds::Endpoint> open(const dds::Entity& participant, const dds_topic_descriptor_t* type, const std::string& ros_topic, Profile profile,
                           dds::Role role) {
  dds::Qos q;
  if (profile == Profile::sensor_data) {
    dds_qset_reliability(q.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 5);
  } else {
    dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 10);
  }
  dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
  const std::string name = dds_topic(ros_topic);
  AGV_ASSIGN_OR_RETURN(dds::Entity topic, dds::make_entity(dds_create_topic(participant.get(), type, name.c_str(), nullptr, nullptr),
                                                           "create topic " + name));
  const dds_entity_t e = role == dds::Role::reader ? dds_create_reader(participant.get(), topic.get(), q.get(), nullptr)
                                                   : dds_create_writer(participant.get(), topic.get(), q.get(), nullptr);
  AGV_ASSIGN_OR_RETURN(dds::Entity entity, dds::make_entity(e, std::string(role == dds::Role::reader ? "create reader " : "create writer ") + name));
  return dds::Endpoint{std::move(topic), std::move(entity)};
}

}  // namespace agv::ros2
