#pragma once
// The checks a model passes before it drives, beyond its contract: a model
// signed by a trusted key can still be broken (a training bug, a file
// corrupted before signing), and a signature says nothing about that.
//
//  1. Parameter digest: the FNV-1a 64 of the initializers equals the
//     exporter's agv.parameter_digest; any changed weight, even one bit,
//     fails (self_test_failed).
//  2. Parameter bounds: no |weight| above the model's own agv.max_abs_parameter
//     nor above the vehicle's limit (out_of_range): a weight of 3.4e38 is
//     refused even when its metadata is consistent.
//  3. Golden set: N stored states whose outputs before the final tanh are
//     reproduced within tolerance; the exporter chose them so every hidden
//     unit is active in one of them (out of range of saturation, so a change
//     anywhere in the network shows).
#include <memory>

#include "agv/model_error.hpp"
#include "agv/onnx_model.hpp"

namespace agv {

struct SelfTestLimits {
  double atol = 2e-5, rtol = 1e-5;  // per logit: |got - stored| <= atol + rtol |stored|
  float max_abs_parameter = 1000.0f;  // the vehicle's own bound, whatever the model declares
  int min_golden_pairs = 8;
};

struct SelfTestReport {
  int golden_pairs = 0;
  double worst_error = 0.0;  // max |got - stored| over every logit of every pair
  float max_abs_parameter = 0.0f;
};

// ModelFault::self_test_failed (digest, golden set, missing or unreadable
// metadata) or ModelFault::out_of_range (parameter bounds).
Result<SelfTestReport, ModelError> run_model_self_test(const std::shared_ptr<const CompiledModel>& model, const SelfTestLimits& limits = {});

}  // namespace agv
