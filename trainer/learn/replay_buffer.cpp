#include "learn/replay_buffer.hpp"

#include <algorithm>
#include <stdexcept>

namespace agv::learn {

// Row layout: s (S), a (A), r, s_next (S), not_terminal.
ReplayBuffer::ReplayBuffer(std::size_t capacity, int state_size, int action_size)
    : capacity_(capacity), S_(state_size), A_(action_size), stride_(static_cast<std::size_t>(2 * state_size + action_size + 2)) {
  if (capacity == 0) throw std::invalid_argument("replay buffer capacity must be positive");
  data_.resize(capacity_ * stride_);
}

void ReplayBuffer::insert(const Transition& t) {
  std::lock_guard<std::mutex> lock(mu_);
  float* row = data_.data() + (inserted_ % capacity_) * stride_;
  row = std::copy(t.s.begin(), t.s.end(), row);
  row = std::copy(t.a.begin(), t.a.end(), row);
  *row++ = t.r;
  row = std::copy(t.s_next.begin(), t.s_next.end(), row);
  *row = t.terminal ? 0.0f : 1.0f;
  ++inserted_;
}

void ReplayBuffer::insert_rows(std::span<const float> rows) {
  std::lock_guard<std::mutex> lock(mu_);
  for (std::size_t off = 0; off + stride_ <= rows.size(); off += stride_) {
    std::copy(rows.begin() + off, rows.begin() + off + stride_, data_.begin() + (inserted_ % capacity_) * stride_);
    ++inserted_;
  }
}

void ReplayBuffer::sample(int batch_size, sim::Rng& rng, Batch& out) const {
  out.s.resize(S_, batch_size);
  out.a.resize(A_, batch_size);
  out.s_next.resize(S_, batch_size);
  out.r.resize(batch_size);
  out.not_terminal.resize(batch_size);
  std::lock_guard<std::mutex> lock(mu_);
  const std::size_t n = std::min<std::uint64_t>(inserted_, capacity_);
  for (int j = 0; j < batch_size; ++j) {
    const std::size_t i = static_cast<std::size_t>(rng.uniform() * static_cast<double>(n));
    const float* row = data_.data() + std::min(i, n - 1) * stride_;
    std::copy(row, row + S_, out.s.col(j).data());
    std::copy(row + S_, row + S_ + A_, out.a.col(j).data());
    out.r(j) = row[S_ + A_];
    std::copy(row + S_ + A_ + 1, row + 2 * S_ + A_ + 1, out.s_next.col(j).data());
    out.not_terminal(j) = row[2 * S_ + A_ + 1];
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
