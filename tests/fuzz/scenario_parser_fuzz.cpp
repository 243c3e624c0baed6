// libFuzzer target for the scenario parser: arbitrary text must give a
// scenario or a status, never a crash, a hang or an unbounded allocation; a
// scenario that parses must also build an environment (or be refused).
#include <cstddef>
#include <cstdint>
#include <string>

#include "sim/environment.hpp"
#include "sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto sc = agv::sim::parse_scenario(text, "fuzz.yaml");
  if (sc.ok()) (void)agv::sim::Environment::create(*sc, {});
  return 0;
}
