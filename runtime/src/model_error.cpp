#include "agv/model_error.hpp"

namespace agv {

const char* to_string(ModelFault f) {
  switch (f) {
    case ModelFault::invalid_model: return "invalid_model";
    case ModelFault::non_finite_weights: return "non_finite_weights";
    case ModelFault::contract_mismatch: return "contract_mismatch";
    case ModelFault::self_test_failed: return "self_test_failed";
    case ModelFault::out_of_range: return "out_of_range";
  }
  return "unknown";
}

}  // namespace agv
