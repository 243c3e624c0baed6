// agv fleet [--domain D] [--json] [--watch] [--wait S]: every vehicle on a
// domain with its model in use, a model in shadow, its accepted, rejected,
// promoted, refused and rolled-back counts and the last event with its reason,
// from the vehicles' own statuses (agv/vehicle, transient-local).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "agv/dds/vehicle_status_reader.hpp"
#include "cli/arg_checks.hpp"
#include "cli/commands.hpp"
#include "cli/errors.hpp"

namespace agv::cli {
namespace {

struct FleetArgs {
  int domain = 0;
  bool json = false, watch = false;
  double wait = 2.0;
};

std::atomic<bool> g_fleet_stop{false};
extern "C" void fleet_stop(int) { g_fleet_stop.store(true); }

nlohmann::json to_json(const dds::VehicleStatus& v) {
  return {{"vehicle_id", v.vehicle_id}, {"model_version", v.model_version}, {"shadow_version", v.shadow_version},
          {"accepted", v.accepted},     {"rejected", v.rejected},           {"promoted", v.promoted},
          {"refused", v.refused},       {"rolled_back", v.rolled_back},     {"last_event", v.last_event},
          {"last_event_version", v.last_event_version}, {"last_reason", v.last_reason}, {"last_detail", v.last_detail}};
}

void print_table(const std::map<std::string, dds::VehicleStatus>& fleet, int domain) {
  std::printf("%zu vehicle(s) on domain %d\n", fleet.size(), domain);
  if (fleet.empty()) return;
  std::printf("%-20s %8s %8s %8s %8s %8s %8s %8s  %s\n", "vehicle", "model", "shadow", "accepted", "rejected", "promoted", "refused",
              "rollback", "last event");
  for (const auto& [id, v] : fleet) {
    std::string last = v.last_event.empty() ? "-" : v.last_event + " v" + std::to_string(v.last_event_version);
    if (!v.last_reason.empty() && (v.last_event == "model_rejected" || v.last_event == "model_refused" || v.last_event == "model_rolled_back"))
      last += " (" + v.last_reason + ": " + v.last_detail + ")";
    std::printf("%-20s %8llu %8s %8llu %8llu %8llu %8llu %8llu  %s\n", id.c_str(), static_cast<unsigned long long>(v.model_version),
                v.shadow_version ? std::to_string(v.shadow_version).c_str() : "-", static_cast<unsigned long long>(v.accepted),
                static_cast<unsigned long long>(v.rejected), static_cast<unsigned long long>(v.promoted),
                static_cast<unsigned long long>(v.refused), static_cast<unsigned long long>(v.rolled_back), last.c_str());
  }
}

int run_fleet(const FleetArgs& a) {
  auto reader = dds::VehicleStatusReader::open(a.domain);
  if (!reader.ok()) return fail("fleet", reader.status());
  // Statuses are transient-local: matching and delivery take a moment.
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.wait);
  while (std::chrono::steady_clock::now() < until) {
    (void)reader->poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::map<std::string, dds::VehicleStatus> shown = reader->poll();
  auto show = [&](const std::map<std::string, dds::VehicleStatus>& fleet) {
    if (a.json) {
      nlohmann::json j = {{"domain", a.domain}, {"vehicles", nlohmann::json::array()}};
      for (const auto& [id, v] : fleet) j["vehicles"].push_back(to_json(v));
      std::cout << j.dump() << std::endl;
    } else {
      print_table(fleet, a.domain);
    }
  };
  show(shown);
  if (!a.watch) return 0;
  std::signal(SIGINT, fleet_stop);
  std::signal(SIGTERM, fleet_stop);
  while (!g_fleet_stop.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const auto& now = reader->poll();
    bool changed = now.size() != shown.size();
    for (const auto& [id, v] : now)
      changed = changed || !shown.count(id) || to_json(shown.at(id)) != to_json(v);
    if (changed) shown = now, show(shown);
  }
  return 0;
}

}  // namespace

Runner add_fleet_command(CLI::App& app) {
  auto args = std::make_shared<FleetArgs>();
  CLI::App* sub = app.add_subcommand("fleet", "Every vehicle on a DDS domain: model in use and in shadow, update counts, last event");
  sub->add_option("--domain", args->domain, "DDS domain id (CYCLONEDDS_URI is honoured)")->check(CLI::Range(0, 230));
  sub->add_flag("--json", args->json, "One JSON object (per change with --watch)");
  sub->add_flag("--watch", args->watch, "Keep listening and print again on every change, until interrupted");
  sub->add_option("--wait", args->wait, "Seconds to gather statuses before the first print")->check(CLI::Range(0.1, 600.0));
  return [args] { return run_fleet(*args); };
}

}  // namespace agv::cli
