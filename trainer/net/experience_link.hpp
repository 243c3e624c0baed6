#pragma once
// Remote experience over DDS (agv/experience): workers on other machines
// collect transitions and publish them in batches; the trainer inserts them
// into its replay buffer, next to (or instead of) its local workers.
#include <atomic>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "agv/dds/topics.hpp"
#include "learn/transition.hpp"

namespace agv::net {

class ExperiencePublisher : public learn::TransitionSink {
 public:
  static Result<std::unique_ptr<ExperiencePublisher>> create(dds_domainid_t domain, std::string worker_id, int state_size,
                                                             int action_size, int batch_transitions);
  void insert(const learn::Transition& t) override;  // buffers; publishes a full batch
  Status flush();
  std::uint64_t published() const { return published_; }
  void set_model_version(std::uint64_t v) { model_version_ = v; }

 private:
  ExperiencePublisher() = default;
  dds::Entity participant_;
  dds::Endpoint writer_;
  std::string worker_id_;
  learn::TransitionLayout layout_;
  int batch_ = 0;
  std::vector<float> rows_;
  std::uint64_t sequence_ = 0, published_ = 0, model_version_ = 0;
};

class ExperienceSubscriber {
 public:
  // `on_rows` gets rows in learn::TransitionLayout on the subscriber's thread.
  using Handler = std::function<void(std::span<const float> rows, std::uint32_t count)>;
  static Result<std::unique_ptr<ExperienceSubscriber>> start(dds_domainid_t domain, int state_size, int action_size, Handler on_rows);
  ~ExperienceSubscriber();
  std::uint64_t received() const { return received_.load(); }
  std::uint64_t refused() const { return refused_.load(); }

 private:
  ExperienceSubscriber() = default;
  void loop();
  void handle(const agv_msg_ExperienceBatch& batch);
  dds::Entity participant_;
  dds::Endpoint reader_;
  dds::ReaderWaitset waitset_;
  learn::TransitionLayout layout_;
  Handler on_rows_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> received_{0}, refused_{0};
  std::thread thread_;
};

}  // namespace agv::net
