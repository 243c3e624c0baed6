#include "learn/replay_buffer.hpp"

#include <algorithm>
#include <stdexcept>

namespace agv::learn {

ReplayBuffer::ReplayBuffer(std::size_t capacity, int state_size, int action_size)
    : capacity_(capacity), layout_{state_size, action_size} {
  if (capacity == 0) throw std::invalid_argument("replay buffer capacity must be positive");
  data_.resize(capacity_ * layout_.stride());
}

void ReplayBuffer::insert(const Transition& t) {
  std::lock_guard<std::mutex> lock(mu_);
  layout_.write(t, data_.data() + (inserted_ % capacity_) * layout_.stride());
  ++inserted_;
}

void ReplayBuffer::insert_rows(std::span<const float> rows) {
  std::lock_guard<std::mutex> lock(mu_);
  const std::size_t stride = layout_.stride();
  for (std::size_t off = 0; off + stride <= rows.size(); off += stride) {
    std::copy(rows.begin() + off, rows.begin() + off + stride, data_.begin() + (inserted_ % capacity_) * stride);
    ++inserted_;
  }
}

void ReplayBuffer::sample(int batch_size, sim::Rng& rng, Batch& out) const {
  const int S = layout_.S, A = layout_.A;
  out.s.resize(S, batch_size);
  out.a.resize(A, batch_size);
  out.s_next.resize(S, batch_size);
  out.r.resize(batch_size);
  out.not_terminal.resize(batch_size);
  std::lock_guard<std::mutex> lock(mu_);
  const std::size_t n = std::min<std::uint64_t>(inserted_, capacity_);
  for (int j = 0; j < batch_size; ++j) {
    const std::size_t i = static_cast<std::size_t>(rng.uniform() * static_cast<double>(n));
    const float* row = data_.data() + std::min(i, n - 1) * layout_.stride();
    std::copy(row, row + S, out.s.col(j).data());
    std::copy(row + layout_.action(), row + layout_.action() + A, out.a.col(j).data());
    out.r(j) = row[layout_.reward()];
    std::copy(row + layout_.next_state(), row + layout_.next_state() + S, out.s_next.col(j).data());
    out.not_terminal(j) = row[layout_.not_terminal()];
  }
}

std::size_t ReplayBuffer::size() const {
  std::lock_guard<std::mutex> lock(mu_);
  return static_cast<std::size_t>(std::min<std::uint64_t>(inserted_, capacity_));
}

std::uint64_t ReplayBuffer::inserted() const {
  std::lock_guard<std::mutex> lock(mu_);
  return inserted_;
}

void ReplayBuffer::restore(std::vector<float> data, std::uint64_t inserted) {
  std::lock_guard<std::mutex> lock(mu_);
  if (data.size() != data_.size()) throw std::invalid_argument("replay buffer snapshot has the wrong size");
  data_ = std::move(data);
  inserted_ = inserted;
}

}  // namespace agv::learn
