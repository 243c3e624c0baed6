#pragma once
// Fixed-capacity replay buffer (a ring over flat float storage) with uniform
// sampling. Safe for concurrent inserts from worker threads and sampling by
// the learner (one mutex; a sample copies its batch out under the lock).
//
// Memory per transition: (2 * state + action + 2) floats = 4 * (2 S + A + 2)
// bytes: 440 B for the default S = 52, A = 4, so 1e6 transitions take 440 MB.
#include <cstdint>
#include <mutex>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "learn/transition.hpp"
#include "sim/rng.hpp"

namespace agv::learn {

struct Batch {
  Eigen::MatrixXf s, a, s_next;  // features x batch
  Eigen::RowVectorXf r, not_terminal;
};

class ReplayBuffer : public TransitionSink {
 public:
  ReplayBuffer(std::size_t capacity, int state_size, int action_size);

  void insert(const Transition& t) override;
  // Rows in TransitionLayout, as experience batches carry them.
  void insert_rows(std::span<const float> rows);
  // Uniform over what is stored; `rng` is the learner's, so a seeded run
  // samples the same indices.
  void sample(int batch_size, sim::Rng& rng, Batch& out) const;

  std::size_t size() const;
  std::size_t capacity() const { return capacity_; }
  std::uint64_t inserted() const;  // ever, including overwritten
  std::size_t bytes_per_transition() const { return layout_.stride() * sizeof(float); }

  // Raw access for checkpoints (under the caller's quiescence).
  const std::vector<float>& storage() const { return data_; }
  void restore(std::vector<float> data, std::uint64_t inserted);

 private:
  std::size_t capacity_;
  TransitionLayout layout_;
  std::vector<float> data_;
  std::uint64_t inserted_ = 0;
  mutable std::mutex mu_;
};

}  // namespace agv::learn
