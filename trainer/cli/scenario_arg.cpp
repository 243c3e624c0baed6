#include "cli/scenario_arg.hpp"

#include <cstdlib>
#include <filesystem>

#include "files/data_dir.hpp"
#include "sim/random_scenario.hpp"

namespace agv::cli {

std::string scenario_dir() {
  if (const char* env = std::getenv("AGV_SCENARIO_DIR")) return env;
  return files::data_path("scenarios");
}

Result<sim::Scenario> resolve_scenario(const std::string& arg, std::uint64_t seed) {
  namespace fs = std::filesystem;
  if (arg == "random") return sim::random_scenario({}, seed);
  if (fs::exists(arg)) return sim::load_scenario(arg);
  for (const std::string& name : {arg, arg + ".yaml"}) {
    const fs::path shipped = fs::path(scenario_dir()) / name;
    if (fs::exists(shipped)) return sim::load_scenario(shipped.string());
  }
  return Status{StatusCode::io_error, "no scenario file '" + arg + "' (nor a shipped scenario of that name in " +
                                          scenario_dir() + ")"};
}

}  // namespace agv::cli
