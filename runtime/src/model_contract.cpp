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

namespace {

Result<std::string> required(const CompiledModel& m, const char* key) {
  const auto it = m.metadata().find(key);
  if (it == m.metadata().end()) return Status{StatusCode::invalid_argument, std::string("model metadata lacks '") + key + "'"};
  return it->second;
}

}  // namespace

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
    auto theirs = required(model, c.key);
    if (!theirs.ok()) return theirs.status();
    if (*theirs != c.ours)
      return {StatusCode::mismatch, std::string("model ") + c.key + " '" + *theirs + "' differs from this vehicle's '" + c.ours + "'"};
  }
  return Status::Ok();
}

Status run_golden_self_test(const std::shared_ptr<const CompiledModel>& model, double tolerance) {
  auto in_text = required(*model, metadata_keys::golden_input);
  auto out_text = required(*model, metadata_keys::golden_output);
  if (!in_text.ok()) return in_text.status();
  if (!out_text.ok()) return out_text.status();
  auto in = parse_floats(*in_text);
  auto expected = parse_floats(*out_text);
  if (!in.ok() || !expected.ok()) return {StatusCode::invalid_argument, "golden self-test pair does not parse"};
  if (model->inputs().size() != 1 || model->outputs().size() != 1 ||
      static_cast<std::int64_t>(in->size()) != model->inputs()[0].size() ||
      static_cast<std::int64_t>(expected->size()) != model->outputs()[0].size())
    return {StatusCode::mismatch, "golden self-test pair does not fit the model's input and output"};
  Session session(model);
  std::vector<float> out(expected->size());
  if (Status s = session.run(*in, out); !s.ok()) return s;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!(std::abs(out[i] - (*expected)[i]) <= tolerance))
      return {StatusCode::mismatch, "golden self-test failed at output " + std::to_string(i) + ": " + std::to_string(out[i]) +
                                        " vs " + std::to_string((*expected)[i])};
  return Status::Ok();
}

}  // namespace agv
