// libFuzzer target for the model loader: arbitrary bytes must give a model or
// a status, never a crash, a leak or an unbounded allocation; a model that
// loads must also run.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "agv/onnx_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  agv::LoadOptions opts;
  opts.max_tensor_elements = 1 << 16;  // keep each run small
  opts.max_total_elements = 1 << 18;
  auto model = agv::CompiledModel::load_bytes({data, size}, opts);
  if (!model.ok()) return 0;
  agv::Session session(*model);
  std::vector<std::vector<float>> in, out;
  for (const auto& t : (*model)->inputs()) in.emplace_back(static_cast<std::size_t>(t.size()), 0.5f);
  for (const auto& t : (*model)->outputs()) out.emplace_back(static_cast<std::size_t>(t.size()));
  std::vector<std::span<const float>> ins(in.begin(), in.end());
  std::vector<std::span<float>> outs(out.begin(), out.end());
  (void)session.run(ins, outs);
  return 0;
}
