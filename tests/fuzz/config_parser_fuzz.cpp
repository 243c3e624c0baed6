// libFuzzer target for the training-config parser: arbitrary text must give a
// config or a status, never a crash, a hang or an unbounded allocation.
#include <cstddef>
#include <cstdint>
#include <string>

#include "learn/train_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)agv::learn::parse_train_config(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  return 0;
}
