#include "agv/model_contract.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace agv {

Result<std::uint64_t> parse_model_version(const std::string& text) {
  bool digits = !text.empty() && text.size() <= 16;
  for (char c : text) digits = digits && c >= '0' && c <= '9';
  const std::uint64_t v = digits ? std::strtoull(text.c_str(), nullptr, 10) : 0;
  if (!digits || v < 1 || v > kMaxModelVersion)
    return Status{StatusCode::out_of_range, "model version '" + text + "' is not a whole number in [1, " + std::to_string(kMaxModelVersion) + "]"};
  return v;
}

Result<std::uint64_t> model_version_of(const CompiledModel& model) {
  const auto it = model.metadata().find(metadata_keys::model_version);
  if (it == model.metadata().end()) return std::uint64_t{0};
  auto v = parse_model_version(it->second);
  if (!v.ok()) return Status{v.status().code(), std::string(metadata_keys::model_version) + ": " + v.status().message()};
  return v;
}

std::string describe_tentacles(const TentacleFamily& f) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "r_min=%.9g;rho=%.9g;n=%d", f.r_min, f.rho, f.n);
  return buf;
}

std::string format_floats(std::span<const float> values) {
  std::string out;
  char buf[32];
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.9g", i ? "," : "", static_cast<double>(values[i]));
    out += buf;
  }
  return out;
}

Result<std::vector<float>> parse_floats(const std::string& text) {
  std::vector<float> out;
  const char* p = text.c_str();
  while (*p) {
    char* end = nullptr;
    const float v = std::strtof(p, &end);
    if (end == p || !std::isfinite(v)) return Status{StatusCode::parse_error, "not a list of finite numbers"};
    out.push_back(v);
    p = end;
    if (*p == ',') ++p;
    else if (*p) return Status{StatusCode::parse_error, "numbers must be separated by commas"};
  }
  return out;
}

Result<std::string> required_metadata(const CompiledModel& m, const char* key) {
  const auto it = m.metadata().find(key);
  if (it == m.metadata().end()) return Status{StatusCode::invalid_argument, std::string("model metadata lacks '") + key + "'"};
  return it->second;
}

Status check_model_contract(const CompiledModel& model, const StateSpec& spec, const ActionDecodeConfig& action) {
  if (model.inputs().size() != 1 || model.outputs().size() != 1)
    return {StatusCode::mismatch, "an actor has one input and one output"};
  if (model.inputs()[0].size() != spec.size())
    return {StatusCode::mismatch, "model input holds " + std::to_string(model.inputs()[0].size()) + " floats, the state spec " +
                                      std::to_string(spec.size())};
  if (model.outputs()[0].size() != action.size())
    return {StatusCode::mismatch, "model output holds " + std::to_string(model.outputs()[0].size()) +
                                      " floats, the action decode " + std::to_string(action.size())};
  const struct {
    const char* key;
    std::string ours;
  } checks[] = {{metadata_keys::state_spec_hash, hash_to_hex(spec.hash())},
                {metadata_keys::tentacles, describe_tentacles(spec.tentacles)},
                {metadata_keys::action_decode, action.describe()}};
  for (const auto& c : checks) {
    auto theirs = required_metadata(model, c.key);
    if (!theirs.ok()) return theirs.status();
    if (*theirs != c.ours)
      return {StatusCode::mismatch, std::string("model ") + c.key + " '" + *theirs + "' differs from this vehicle's '" + c.ours + "'"};
  }
  return Status::Ok();
}

}  // namespace agv
