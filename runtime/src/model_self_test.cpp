#include "agv/model_self_test.hpp"

#include <cmath>
#include <cstdlib>
#include <vector>

#include "agv/model_contract.hpp"
#include "agv/state_spec.hpp"

namespace agv {
namespace {

ModelError failed(const std::string& why) { return ModelError({StatusCode::mismatch, why}, ModelFault::self_test_failed); }

// Missing self-test metadata is a failed self-test, not a malformed model.
Result<std::string, ModelError> text_of(const CompiledModel& model, const char* key) {
  auto text = required_metadata(model, key);
  if (!text.ok()) return ModelError(text.status(), ModelFault::self_test_failed);
  return std::move(text).value();
}

Result<std::vector<float>, ModelError> floats_of(const CompiledModel& model, const char* key) {
  AGV_ASSIGN_OR_RETURN(const std::string text, text_of(model, key));
  auto v = parse_floats(text);
  if (!v.ok()) return ModelError({StatusCode::parse_error, std::string(key) + ": " + v.status().message()}, ModelFault::self_test_failed);
  return std::move(v).value();
}

Result<float, ModelError> check_bounds(const CompiledModel& model, const SelfTestLimits& limits) {
  AGV_ASSIGN_OR_RETURN(const std::vector<float> declared, floats_of(model, metadata_keys::max_abs_parameter));
  if (declared.size() != 1) return failed(std::string(metadata_keys::max_abs_parameter) + " is not one number");
  const float largest = model.max_abs_parameter();
  if (largest > declared[0])
    return ModelError({StatusCode::out_of_range, "a parameter of magnitude " + std::to_string(largest) + " exceeds the model's own bound " +
                                                     std::to_string(declared[0]) + " (agv.max_abs_parameter): changed after export"},
                      ModelFault::out_of_range);
  if (largest > limits.max_abs_parameter)
    return ModelError({StatusCode::out_of_range, "a parameter of magnitude " + std::to_string(largest) + " exceeds this vehicle's limit " +
                                                     std::to_string(limits.max_abs_parameter)},
                      ModelFault::out_of_range);
  return largest;
}

}  // namespace

Result<SelfTestReport, ModelError> run_model_self_test(const std::shared_ptr<const CompiledModel>& model, const SelfTestLimits& limits) {
  if (!model) return failed("no model");
  if (model->inputs().size() != 1 || model->outputs().size() != 1) return failed("the self-test needs one input and one output");
  SelfTestReport report;

  AGV_ASSIGN_OR_RETURN(const std::string digest, text_of(*model, metadata_keys::parameter_digest));
  if (digest != hash_to_hex(model->parameter_digest()))
    return failed("parameter digest " + hash_to_hex(model->parameter_digest()) + " differs from the exporter's " + digest +
                  " (agv.parameter_digest): a weight changed after export");
  AGV_ASSIGN_OR_RETURN(report.max_abs_parameter, check_bounds(*model, limits));

  AGV_ASSIGN_OR_RETURN(const std::string count_text, text_of(*model, metadata_keys::golden_pairs));
  AGV_ASSIGN_OR_RETURN(const std::vector<float> states, floats_of(*model, metadata_keys::golden_states));
  AGV_ASSIGN_OR_RETURN(const std::vector<float> logits, floats_of(*model, metadata_keys::golden_logits));
  const std::size_t in = static_cast<std::size_t>(model->inputs()[0].size()), out = static_cast<std::size_t>(model->outputs()[0].size());
  const int pairs = std::atoi(count_text.c_str());
  if (pairs < limits.min_golden_pairs || std::to_string(pairs) != count_text)
    return failed("the golden set holds '" + count_text + "' pairs, at least " + std::to_string(limits.min_golden_pairs) + " are needed");
  if (states.size() != in * static_cast<std::size_t>(pairs) || logits.size() != out * static_cast<std::size_t>(pairs))
    return failed("the golden set's states or logits do not fit " + count_text + " pairs of the model's input and output");

  Session session(model);
  std::vector<float> got(out);
  for (int p = 0; p < pairs; ++p) {
    const std::span<const float> x(states.data() + p * in, in), want(logits.data() + p * out, out);
    if (Status s = session.run_unsquashed(x, got); !s.ok()) return ModelError(s, ModelFault::self_test_failed);
    for (std::size_t i = 0; i < out; ++i) {
      const double err = std::abs(static_cast<double>(got[i]) - want[i]);
      if (!(err <= limits.atol + limits.rtol * std::abs(want[i])))
        return failed("golden pair " + std::to_string(p) + " of " + count_text + ", output " + std::to_string(i) + ": " +
                      std::to_string(got[i]) + " before squashing, stored " + std::to_string(want[i]));
      report.worst_error = std::max(report.worst_error, err);
    }
  }
  report.golden_pairs = pairs;
  return report;
}

}  // namespace agv
