#pragma once
// Remote experience over DDS (agv/experience): workers on other machines
// collect transitions and publish them in batches; the trainer inserts them
// into its replay buffer, next to (or instead of) its local workers.
#include <atomic>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <memory>
#include <mutex>

#include "agv/dds/policy_signature.hpp"
#include "agv/dds/topics.hpp"
#include "learn/transition.hpp"
#include "net/experience_guard.hpp"

namespace agv::net {

class ExperiencePublisher : public learn::TransitionSink {
 public:
  // `key` signs every batch (null: unsigned, for a trainer relying on DDS Security).
  static Result<std::unique_ptr<ExperiencePublisher>> create(dds_domainid_t domain, std::string worker_id, int state_size,
                                                             int action_size, int batch_transitions,
                                                             std::shared_ptr<const dds::Ed25519Key> key = nullptr);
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
  std::shared_ptr<const dds::Ed25519Key> key_;
  std::vector<float> rows_;
  std::uint64_t sequence_ = 0, published_ = 0, model_version_ = 0;
};

class ExperienceSubscriber {
 public:
  // Batches pass the guard (experience_guard.hpp) first; `take_room(count)`
  // asks the learner's rate limiter; `on_rows` gets the admitted rows in
  // learn::TransitionLayout. Both run on the subscriber's thread.
  using Handler = std::function<void(std::span<const float> rows, std::uint32_t count)>;
  static Result<std::unique_ptr<ExperienceSubscriber>> start(dds_domainid_t domain, ExperienceLimits limits,
                                                             std::function<bool(std::uint32_t)> take_room, Handler on_rows);
  ~ExperienceSubscriber();
  std::uint64_t received() const { return received_.load(); }  // rows inserted
  std::uint64_t refused() const { return refused_.load(); }    // batches refused or from a dropped worker
  std::uint64_t throttled() const { return throttled_.load(); }
  std::map<std::string, WorkerRecord> workers() const;

 private:
  ExperienceSubscriber() = default;
  void loop();
  void handle(const agv_msg_ExperienceBatch& batch);
  dds::Entity participant_;
  dds::Endpoint reader_;
  dds::ReaderWaitset waitset_;
  std::unique_ptr<ExperienceGuard> guard_;
  mutable std::mutex guard_mu_;  // the guard's figures are read from other threads
  std::function<bool(std::uint32_t)> take_room_;
  Handler on_rows_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> received_{0}, refused_{0}, throttled_{0};
  std::thread thread_;
};

}  // namespace agv::net
