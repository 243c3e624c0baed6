# agv_runtime_dds: signed model updates over Cyclone DDS, swapped in without
# blocking the control loop. Separate from agv_runtime so that the runtime
# stays free of DDS and OpenSSL.
find_package(CycloneDDS REQUIRED)
find_package(OpenSSL 3 REQUIRED)

idlc_generate(TARGET agv_idl FILES ${PROJECT_SOURCE_DIR}/proto/agv.idl)

add_library(agv_runtime_dds
  src/policy_signature.cpp
  src/model_slot.cpp
  src/shadow_trial.cpp
  src/model_rollout.cpp
  src/policy_verifier.cpp
  src/policy_subscriber.cpp
  src/policy_publisher.cpp
  src/vehicle_status_reader.cpp
  src/hot_swap_vehicle.cpp
)
add_library(agv::runtime_dds ALIAS agv_runtime_dds)
target_include_directories(agv_runtime_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(agv_runtime_dds PUBLIC agv_runtime agv_idl CycloneDDS::ddsc Threads::Threads PRIVATE OpenSSL::Crypto)
