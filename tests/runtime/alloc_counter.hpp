#pragma once
// Counts global operator new calls in this test binary, so real-time paths can
// be checked for "no allocation".
#include <atomic>
#include <cstddef>

namespace agv::test {
std::size_t allocations();
}
