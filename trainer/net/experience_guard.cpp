#include "net/experience_guard.hpp"

#include <cmath>
#include <cstdio>

namespace agv::net {

std::string experience_signed_bytes(const BatchView& b) {
  const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(b.data.data()), b.data.size_bytes());
  const dds::Sha256 digest = dds::sha256(bytes);
  std::string out = "agv-experience-v1\n" + b.worker_id + "\n" + std::to_string(b.sequence) + "\n" + std::to_string(b.state_size) + "\n" +
                    std::to_string(b.action_size) + "\n" + std::to_string(b.count) + "\n" + std::to_string(b.model_version) + "\n" +
                    b.key_id + "\n";
  out.append(reinterpret_cast<const char*>(digest.data()), digest.size());
  return out;
}

std::string ExperienceGuard::problem(const BatchView& b) const {
  const learn::TransitionLayout& L = limits_.layout;
  if (static_cast<int>(b.state_size) != L.S || static_cast<int>(b.action_size) != L.A)
    return "shape " + std::to_string(b.state_size) + "+" + std::to_string(b.action_size) + ", this trainer's " + std::to_string(L.S) + "+" +
           std::to_string(L.A);
  if (b.count == 0 || b.data.size() != static_cast<std::size_t>(b.count) * L.stride()) return "the row count does not match the data";
  if (!b.key_id.empty() || limits_.require_signature) {
    const dds::Ed25519Key* key = nullptr;
    for (const auto& k : limits_.trusted)
      if (k->key_id() == b.key_id) key = k.get();
    if (!key) return b.key_id.empty() ? "unsigned" : "signed by an unknown key " + b.key_id;
    if (!key->verify(dds::as_bytes(experience_signed_bytes(b)), b.signature)) return "the signature does not verify";
  }
  for (std::uint32_t i = 0; i < b.count; ++i) {
    const float* row = b.data.data() + i * L.stride();
    char where[48];
    std::snprintf(where, sizeof where, "row %u: ", i);
    for (std::size_t k = 0; k < L.stride(); ++k)
      if (!std::isfinite(row[k])) return std::string(where) + "a non-finite value";
    for (int k = 0; k < L.S; ++k)
      if (std::abs(row[k]) > limits_.max_abs_state || std::abs(row[L.next_state() + k]) > limits_.max_abs_state)
        return std::string(where) + "a state feature outside [-2, 2]";
    for (int k = 0; k < L.A; ++k)
      if (std::abs(row[L.action() + k]) > 1.0f) return std::string(where) + "an action outside [-1, 1]";
    const float r = row[L.reward()];
    if (r < limits_.reward.min || r > limits_.reward.max)
      return std::string(where) + "reward " + std::to_string(r) + " outside the reward function's [" + std::to_string(limits_.reward.min) +
             ", " + std::to_string(limits_.reward.max) + "]";
    const float nt = row[L.not_terminal()];
    if (nt != 0.0f && nt != 1.0f) return std::string(where) + "not_terminal is neither 0 nor 1";
  }
  return {};
}

Admission ExperienceGuard::admit(const BatchView& b, const std::function<bool(std::uint32_t)>& take_room,
                                 std::chrono::steady_clock::time_point now) {
  WorkerRecord& w = workers_[b.worker_id];
  if (w.dropped) return Admission::refuse;
  if (std::string why = problem(b); !why.empty()) {
    ++w.refused;
    w.dropped = true;
    w.why = "refused batch " + std::to_string(b.sequence) + ": " + why;
    return Admission::refuse;
  }
  Window& win = windows_[b.worker_id];
  if (now - win.start > std::chrono::seconds(2)) win = {now, 0};
  win.rows += b.count;
  if (static_cast<double>(win.rows) > 2.0 * limits_.max_rows_per_second) {
    w.dropped = true;
    w.why = "flooding: " + std::to_string(win.rows) + " rows within 2 s, the limit is " + std::to_string(static_cast<long>(limits_.max_rows_per_second)) +
            " per second";
    return Admission::refuse;
  }
  if (!take_room(b.count)) {
    ++w.throttled;
    return Admission::throttle;
  }
  ++w.batches;
  w.rows += b.count;
  return Admission::insert;
}

}  // namespace agv::net
