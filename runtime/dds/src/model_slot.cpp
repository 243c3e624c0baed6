#include "agv/dds/model_slot.hpp"

#include <algorithm>

namespace agv::dds {

ModelSlot::ModelSlot(std::unique_ptr<SlotEntry> initial) {
  initial->sequence = 0;
  current_.store(initial.release(), std::memory_order_release);
}

ModelSlot::~ModelSlot() { delete current_.load(); }

void ModelSlot::publish(std::unique_ptr<SlotEntry> entry) {
  std::lock_guard<std::mutex> lock(mu_);
  entry->sequence = next_sequence_++;
  SlotEntry* old = current_.exchange(entry.release(), std::memory_order_acq_rel);
  retired_.emplace_back(old);
}

void ModelSlot::reclaim() {
  std::lock_guard<std::mutex> lock(mu_);
  // The control thread has acquired an entry of sequence `seen`: every
  // retired entry older than that is no longer in use.
  const std::uint64_t seen = seen_.load(std::memory_order_acquire);
  std::erase_if(retired_, [&](const std::unique_ptr<SlotEntry>& e) { return e->sequence < seen; });
}

std::size_t ModelSlot::retired() const {
  std::lock_guard<std::mutex> lock(mu_);
  return retired_.size();
}

}  // namespace agv::dds
