#include "service/rate_limiter.hpp"

namespace agv::service {

std::uint64_t RateLimiter::needed_locked() const {
  return base_inserts_ + cfg_.warmup + static_cast<std::uint64_t>(updates_ + 1 - base_updates_) * cfg_.inserts_per_update;
}

void RateLimiter::restore(std::uint64_t inserts, long updates, bool rewarm) {
  std::lock_guard<std::mutex> lock(mu_);
  inserts_ = inserts;
  updates_ = updates;
  base_inserts_ = rewarm ? inserts : 0;
  base_updates_ = rewarm ? updates : 0;
}

bool RateLimiter::await_room(std::uint64_t& inserts) {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [&] { return stopped_ || inserts_ < needed_locked() + cfg_.slack; });
  inserts = inserts_;
  return !stopped_;
}

bool RateLimiter::try_insert(std::uint64_t n) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stopped_ || inserts_ >= needed_locked() + cfg_.slack) return false;  // a batch may overshoot by itself, no more
    inserts_ += n;
  }
  cv_.notify_all();
  return true;
}

void RateLimiter::inserted(std::uint64_t n) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    inserts_ += n;
  }
  cv_.notify_all();
}

bool RateLimiter::can_update() const {
  std::lock_guard<std::mutex> lock(mu_);
  return inserts_ >= needed_locked();
}

bool RateLimiter::await_update(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mu_);
  return cv_.wait_for(lock, timeout, [&] { return inserts_ >= needed_locked(); });
}

void RateLimiter::updated(long updates) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    updates_ = updates;
  }
  cv_.notify_all();
}

void RateLimiter::stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopped_ = true;
  }
  cv_.notify_all();
}

std::uint64_t RateLimiter::inserts() const {
  std::lock_guard<std::mutex> lock(mu_);
  return inserts_;
}

long RateLimiter::updates() const {
  std::lock_guard<std::mutex> lock(mu_);
  return updates_;
}

}  // namespace agv::service
