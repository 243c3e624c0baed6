#pragma once
// Counts global operator new calls in the program that links
// agv_alloc_counter (tests and `agv bench`), so the real-time paths can be
// checked for "no allocation" (decide(), Session::run). Eigen's own heap use
// is ruled out separately by the unit tests
// (Eigen::internal::set_is_malloc_allowed(false) around the same calls).
// Not part of the installed runtime: it replaces operator new.
#include <cstddef>

namespace agv::testing {
std::size_t allocations();
}
