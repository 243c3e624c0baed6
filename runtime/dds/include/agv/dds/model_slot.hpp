#pragma once
// The model slot between the policy subscriber (background thread) and the
// control thread. The control thread takes the newest model with one atomic
// load per decision (plus a release store that says it has moved on), never
// waits on a lock and never frees memory: retired models are reclaimed on
// the subscriber's thread once the control thread has moved past them. A
// decision uses one entry from start to end, so it is made by one model.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "agv/planner.hpp"

namespace agv::dds {

struct SlotEntry {
  std::uint64_t model_version = 0;
  std::shared_ptr<const CompiledModel> model;
  Planner planner;  // built off the control thread, then only used by it
  std::uint64_t sequence = 0;  // set by the slot
};

class ModelSlot {
 public:
  explicit ModelSlot(std::unique_ptr<SlotEntry> initial);
  ~ModelSlot();
  ModelSlot(const ModelSlot&) = delete;
  ModelSlot& operator=(const ModelSlot&) = delete;

  // Control thread. The entry stays valid until this thread's next acquire().
  SlotEntry* acquire() {
    SlotEntry* e = current_.load(std::memory_order_acquire);
    seen_.store(e->sequence, std::memory_order_release);
    return e;
  }

  // Any other thread: swap in a new model; the old one is retired.
  void publish(std::unique_ptr<SlotEntry> entry);
  // Frees retired entries the control thread can no longer be using.
  void reclaim();
  std::uint64_t model_version() const { return current_.load(std::memory_order_acquire)->model_version; }
  std::size_t retired() const;

 private:
  std::atomic<SlotEntry*> current_;
  std::atomic<std::uint64_t> seen_{0};
  mutable std::mutex mu_;  // publishers and reclaim only, never the control thread
  std::uint64_t next_sequence_ = 1;
  std::vector<std::unique_ptr<SlotEntry>> retired_;
};

}  // namespace agv::dds
