#pragma once
// A lean ONNX inference engine for small dense networks (the actor).
//
// CompiledModel: loaded from a file or bytes with libonnx's protobuf classes,
// validated, and compiled once into a plan (Eigen matrices, buffer layout).
// It is immutable and shared between threads. Session: one per thread, owns
// the buffers; run() on caller-owned spans allocates nothing.
//
// Supported: IR versions 3..8, default-domain opsets 6..17, float32 tensors of
// static shape or with named dimensions bound at load (LoadOptions::dims), and the operators Gemm, MatMul (2-D), Add (broadcast), Relu,
// LeakyRelu, Tanh, Sigmoid, Clip, Constant, Identity, Flatten, Concat,
// Transpose. Everything else is refused with a status naming the node.
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "agv/model_error.hpp"
#include "agv/status.hpp"

namespace agv {

namespace onnx_rt {
struct Plan;  // the compiled plan (private)
}

struct TensorInfo {
  std::string name;
  std::vector<std::int64_t> shape;    // as compiled: named dimensions bound (LoadOptions)
  std::vector<std::string> dim_params;  // per dimension: its name when symbolic (a batch "N"), else empty
  std::int64_t size() const;
};

struct LoadOptions {
  std::size_t max_model_bytes = 256u << 20;        // larger files are refused unread
  std::int64_t max_tensor_elements = 1 << 24;      // per tensor
  std::int64_t max_total_elements = 1 << 26;       // all buffers together
  int max_nodes = 10000;
  // Named (symbolic) input dimensions, what torch.onnx.export(dynamic_axes=...)
  // writes: each bound to its value in `dims` when listed there, else to
  // `symbolic_dim`. A model bound to a batch of N runs N states per run().
  std::map<std::string, std::int64_t> dims;
  std::int64_t symbolic_dim = 1;
  // The kernels of a dense layer at batch 1 (the actor's case): "auto" (the
  // best this CPU runs: avx512, else avx2, else portable), or one of those
  // by name (refused when the CPU lacks it): for benchmarks and tests.
  std::string kernels = "auto";
};

// Whether LoadOptions::kernels = `name` runs on this CPU ("auto" always does).
bool kernels_available(const std::string& name);

class CompiledModel;
// A loaded model, or why it was refused (ModelFault::invalid_model or
// non_finite_weights).
using ModelResult = Result<std::shared_ptr<const CompiledModel>, ModelError>;

class CompiledModel {
 public:
  static constexpr int kMinIrVersion = 3, kMaxIrVersion = 8;
  static constexpr int kMinOpset = 6, kMaxOpset = 17;

  static ModelResult load_file(const std::string& path, const LoadOptions& opts = {});
  static ModelResult load_bytes(std::span<const std::uint8_t> bytes, const LoadOptions& opts = {});
  ~CompiledModel();

  const std::vector<TensorInfo>& inputs() const;
  const std::vector<TensorInfo>& outputs() const;
  // Operator types in graph order, with repeats (e.g. Gemm, Relu, Gemm, Tanh).
  const std::vector<std::string>& operators() const;
  std::int64_t parameter_count() const;  // elements of all initializers and constants
  // FNV-1a 64 over the initializers' float values in file order (agv/fnv1a.hpp):
  // what the exporter stored as agv.parameter_digest, so a corrupted weight
  // is found even when the file was signed after it broke.
  std::uint64_t parameter_digest() const;
  float max_abs_parameter() const;       // over all initializers and constants
  const std::map<std::string, std::string>& metadata() const;  // metadata_props
  std::int64_t ir_version() const;
  std::int64_t opset() const;
  const onnx_rt::Plan& plan() const { return *plan_; }

 private:
  explicit CompiledModel(std::unique_ptr<onnx_rt::Plan> plan);
  std::unique_ptr<onnx_rt::Plan> plan_;
};

class Session {
 public:
  explicit Session(std::shared_ptr<const CompiledModel> model);
  ~Session();
  Session(Session&&) noexcept;
  Session& operator=(Session&&) noexcept;

  const CompiledModel& model() const { return *model_; }
  // One span per graph input / output, in graph order, each of exactly the
  // tensor's size. Allocates nothing.
  Status run(std::span<const std::span<const float>> inputs, std::span<const std::span<float>> outputs);
  // The single-input, single-output case (the actor).
  Status run(std::span<const float> input, std::span<float> output);
  // As run(), but the output is taken before a final Tanh or Sigmoid (also
  // when fused into the last Gemm): the self-test compares these values, which
  // saturation cannot hide. For verification; it may allocate.
  Status run_unsquashed(std::span<const float> input, std::span<float> output);

 private:
  std::shared_ptr<const CompiledModel> model_;
  std::vector<float> arena_;
  std::vector<float*> values_;  // per value: where its data lives during a run
};

}  // namespace agv
