#pragma once
// Serialized ONNX TensorProto files, a tool format for `agv onnx run` and the
// conformance tests, not something vehicles read (the layout of ONNX's node tests:
// test_data_set_N/input_K.pb, output_K.pb), float32 only.
#include <cstdint>
#include <string>
#include <vector>

#include "agv/status.hpp"

namespace agv {

struct Tensor {
  std::string name;
  std::vector<std::int64_t> shape;
  std::vector<float> data;
};

Result<Tensor> read_tensor_file(const std::string& path);

// max |a - b| <= atol + rtol |b| elementwise (numpy.allclose); `worst` gets
// the index of the largest violation, or -1.
bool all_close(const std::vector<float>& a, const std::vector<float>& b, double rtol, double atol, long* worst = nullptr);

}  // namespace agv
