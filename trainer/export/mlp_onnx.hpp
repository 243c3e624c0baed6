#pragma once
// Writes a dense network (an MLP of Gemm + activation layers) as a real ONNX
// model: opset 13, initializers in raw_data, Gemm with transB = 1 (the
// PyTorch layout, B = W of shape out x in), metadata_props for the model card.
// Readable by onnx.checker and any ONNX runtime.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "agv/status.hpp"
#include "nn/dense_layer.hpp"

namespace agv::exporter {

using nn::Activation;
using nn::DenseLayer;

struct MlpModel {
  std::vector<DenseLayer> layers;
  std::string input_name = "state";
  std::string output_name = "action";
  std::string graph_name = "agv_actor";
  std::map<std::string, std::string> metadata;
  int opset = 13;
  std::string batch_dim;  // empty: a batch of 1; else the batch axis is this named dimension (dynamic batch)
};

// Serialized ModelProto bytes, or a status when the layers do not chain.
Result<std::string> mlp_to_onnx(const MlpModel& model);

// The inverse, for models trained elsewhere or before today's metadata: a
// chain of Gemm (B an initializer, either transB) each optionally followed by
// Relu, Tanh, Sigmoid or LeakyRelu, one input, one output; metadata kept.
// Anything else is refused with the node it stopped at.
Result<MlpModel> mlp_from_onnx(const std::string& bytes);

// The initializers mlp_to_onnx writes (each layer's weight row-major, then its
// bias), hashed as CompiledModel::parameter_digest() hashes them on load.
std::uint64_t parameter_digest(const std::vector<DenseLayer>& layers);

}  // namespace agv::exporter
