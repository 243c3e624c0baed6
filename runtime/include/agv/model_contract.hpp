#pragma once
// What a model file must carry in its metadata_props so that a vehicle can
// trust it drives with the state and action it was trained on, and the
// checks that enforce it. The trainer writes these keys; the planner and the
// DDS subscriber read them.
#include <cstdint>
#include <string>
#include <vector>

#include "agv/action.hpp"
#include "agv/onnx_model.hpp"
#include "agv/state_spec.hpp"

namespace agv {

namespace metadata_keys {
inline constexpr const char* state_spec_hash = "agv.state_spec_hash";  // hash_to_hex(StateSpec::hash())
inline constexpr const char* state_spec = "agv.state_spec";            // StateSpec::describe(), informational
inline constexpr const char* tentacles = "agv.tentacles";              // describe_tentacles(spec.tentacles)
inline constexpr const char* action_decode = "agv.action_decode";      // ActionDecodeConfig::describe()
inline constexpr const char* model_version = "agv.model_version";      // decimal, increasing
inline constexpr const char* training_step = "agv.training_step";      // decimal
// The self-test (agv/model_self_test.hpp):
inline constexpr const char* golden_pairs = "agv.golden_pairs";        // N, decimal
inline constexpr const char* golden_states = "agv.golden_states";      // N states, comma-separated floats, one after the other
inline constexpr const char* golden_logits = "agv.golden_logits";      // the outputs before a final tanh/sigmoid, likewise
inline constexpr const char* golden_uncovered_units = "agv.golden_uncovered_units";  // "U of H": hidden units no golden state activates
inline constexpr const char* parameter_digest = "agv.parameter_digest";  // hash_to_hex(CompiledModel::parameter_digest())
inline constexpr const char* max_abs_parameter = "agv.max_abs_parameter";  // the largest |weight| at export
}  // namespace metadata_keys

// Model versions are whole numbers in [1, kMaxModelVersion] (2^53 - 1, exact
// in JSON and in a double), written in digits: "-1", "1e9" or a value past
// the bound is refused rather than wrapped or clamped, so no version can
// lock a vehicle out of every later update.
inline constexpr std::uint64_t kMaxModelVersion = (std::uint64_t{1} << 53) - 1;
Result<std::uint64_t> parse_model_version(const std::string& text);
// The model's agv.model_version, 0 when it has none; an unreadable one is an error.
Result<std::uint64_t> model_version_of(const CompiledModel& model);

// The value of a metadata key, or invalid_argument "model metadata lacks 'KEY'".
Result<std::string> required_metadata(const CompiledModel& model, const char* key);

std::string describe_tentacles(const TentacleFamily& f);
std::string format_floats(std::span<const float> values);
Result<std::vector<float>> parse_floats(const std::string& text);

// Refuses a model whose input/output sizes, state-spec hash, tentacle
// configuration or action decode do not match ours (mismatch), or that lacks
// the metadata to tell (invalid_argument).
Status check_model_contract(const CompiledModel& model, const StateSpec& spec, const ActionDecodeConfig& action);

}  // namespace agv
