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

// "key=value;" fields of a describe() text, in order.
std::vector<std::pair<std::string, std::string>> spec_fields(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> fields;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find(';', at), text.size());
    const std::string field = text.substr(at, end - at);
    const std::size_t eq = field.find('=');
    if (eq != std::string::npos) fields.emplace_back(field.substr(0, eq), field.substr(eq + 1));
    at = end + 1;
  }
  return fields;
}

// The fields in which the model's spec text and this vehicle's differ:
// "laser.beams 360 (vehicle 541), sectors 12 (vehicle 16)".
std::string spec_differences(const std::string& model_text, const std::string& ours) {
  const auto theirs = spec_fields(model_text), mine = spec_fields(ours);
  auto find = [](const auto& fields, const std::string& key) -> const std::string* {
    for (const auto& [k, v] : fields)
      if (k == key) return &v;
    return nullptr;
  };
  std::string out;
  auto add = [&](const std::string& key, const std::string* a, const std::string* b) {
    out += (out.empty() ? "" : ", ") + key + " " + (a ? *a : "absent") + " (vehicle " + (b ? *b : "absent") + ")";
  };
  for (const auto& [k, v] : theirs)
    if (const std::string* m = find(mine, k); !m || *m != v) add(k, &v, m);
  for (const auto& [k, v] : mine)
    if (!find(theirs, k)) add(k, nullptr, &v);
  return out;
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
    if (*theirs == c.ours) continue;
    std::string message = std::string("model ") + c.key + " '" + *theirs + "' differs from this vehicle's '" + c.ours + "'";
    // The model carries its spec's text: name the fields, not only the hashes.
    const auto text = model.metadata().find(metadata_keys::state_spec);
    if (c.key == std::string(metadata_keys::state_spec_hash) && text != model.metadata().end())
      if (const std::string fields = spec_differences(text->second, spec.describe()); !fields.empty()) message += ": " + fields;
    return {StatusCode::mismatch, message};
  }
  return Status::Ok();
}

}  // namespace agv
