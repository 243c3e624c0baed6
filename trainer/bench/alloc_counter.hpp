#pragma once
// Global operator new calls in the agv binary (benchmarks report them per
// call). Eigen's own heap use is ruled out separately by the unit tests
// (Eigen::internal::set_is_malloc_allowed(false) around the same calls).
#include <cstddef>

namespace agv::bench {
std::size_t allocations();
}
