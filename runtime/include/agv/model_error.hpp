#pragma once
// Why a model was refused, as a type: loading (a malformed or hostile file,
// non-finite weights), the contract (sizes, state spec, tentacles, action
// decode) and the golden self-test each have their reason, so a verifier
// (the DDS subscriber, `agv onnx check`) reports it without reading messages.
#include "agv/status.hpp"

namespace agv {

enum class ModelFault {
  invalid_model,       // does not parse, or fails validation
  non_finite_weights,  // a NaN or inf among the initializers or constants
  contract_mismatch,   // sizes or contract metadata differ from the vehicle's
  self_test_failed,    // digest or golden set do not reproduce, or the self-test metadata is missing
  out_of_range,        // a parameter beyond the model's declared bound or the vehicle's limit
};

const char* to_string(ModelFault f);

struct ModelError : Status {
  ModelFault fault = ModelFault::invalid_model;
  explicit ModelError(Status s, ModelFault f = ModelFault::invalid_model) : Status(std::move(s)), fault(f) {}
};

}  // namespace agv
