#pragma once
// One transition (s, a, r, s', terminal) and its one row layout in flat float
// storage, shared by the replay buffer and the experience link (remote
// workers send the same rows the buffer stores):
//   [ s (S) | a (A) | r | s' (S) | not_terminal ]
#include <algorithm>
#include <cstddef>
#include <span>

namespace agv::learn {

struct Transition {
  std::span<const float> s, a;
  float r = 0.0f;
  std::span<const float> s_next;
  bool terminal = false;  // collision or edge: no bootstrap
};

struct TransitionLayout {
  int S = 0, A = 0;

  std::size_t stride() const { return static_cast<std::size_t>(2 * S + A + 2); }
  std::size_t action() const { return static_cast<std::size_t>(S); }
  std::size_t reward() const { return static_cast<std::size_t>(S + A); }
  std::size_t next_state() const { return static_cast<std::size_t>(S + A + 1); }
  std::size_t not_terminal() const { return static_cast<std::size_t>(2 * S + A + 1); }

  // Writes `t` as one row at `row` (stride() floats).
  void write(const Transition& t, float* row) const {
    std::copy(t.s.begin(), t.s.end(), row);
    std::copy(t.a.begin(), t.a.end(), row + action());
    row[reward()] = t.r;
    std::copy(t.s_next.begin(), t.s_next.end(), row + next_state());
    row[not_terminal()] = t.terminal ? 0.0f : 1.0f;
  }
};

// Where collectors put transitions: the replay buffer, or a remote
// worker's outbox to the trainer.
class TransitionSink {
 public:
  virtual ~TransitionSink() = default;
  virtual void insert(const Transition& t) = 0;
};

}  // namespace agv::learn
