// ONNX backend node tests and pytorch-converted models from Debian's
// libonnx-testdata, run through agv_runtime. Each listed case passes, or is
// skipped with its reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "agv/onnx_model.hpp"
#include "export/tensor_file.hpp"

namespace agv {
namespace {

namespace fs = std::filesystem;
const std::string kData = "/usr/share/libonnx-testdata/data";

struct Case {
  std::string suite;  // node | pytorch-converted
  std::string name;
  std::string skip;   // non-empty: why this case is not run
};

std::vector<Case> cases() {
  std::vector<Case> out;
  const std::vector<std::string> prefixes = {"test_gemm_", "test_matmul_2d", "test_add", "test_relu", "test_leakyrelu",
                                             "test_tanh", "test_sigmoid", "test_clip", "test_identity", "test_flatten",
                                             "test_concat_"};
  if (fs::exists(kData + "/node"))
    for (const auto& e : fs::directory_iterator(kData + "/node")) {
      const std::string n = e.path().filename().string();
      bool wanted = false;
      for (const auto& p : prefixes) wanted = wanted || n.rfind(p, 0) == 0;
      if (!wanted) continue;
      Case c{"node", n, ""};
      if (n == "test_add_uint8" || n.find("int8") != std::string::npos) c.skip = "integer tensors: the runtime is float32 only";
      if (n == "test_identity_opt" || n == "test_identity_sequence") c.skip = "optional/sequence types: the runtime takes tensors only";
      out.push_back(c);
    }
  for (const char* n : {"test_Linear", "test_Linear_no_bias", "test_ReLU", "test_Tanh", "test_Sigmoid", "test_LeakyReLU",
                        "test_LeakyReLU_with_negval"})
    out.push_back({"pytorch-converted", n, ""});
  std::sort(out.begin(), out.end(), [](const Case& a, const Case& b) { return a.name < b.name; });
  return out;
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.suite << "/" << c.name; }

class Conformance : public ::testing::TestWithParam<Case> {};

TEST_P(Conformance, MatchesTheReferenceOutputs) {
  const Case& c = GetParam();
  if (!c.skip.empty()) GTEST_SKIP() << c.skip;
  const std::string dir = kData + "/" + c.suite + "/" + c.name;
  auto model = CompiledModel::load_file(dir + "/model.onnx");
  ASSERT_TRUE(model.ok()) << model.status().to_string();
  Session session(*model);
  int sets = 0;
  for (int set = 0; fs::exists(dir + "/test_data_set_" + std::to_string(set)); ++set, ++sets) {
    const std::string data = dir + "/test_data_set_" + std::to_string(set);
    std::vector<Tensor> inputs, expected;
    for (std::size_t i = 0; i < (*model)->inputs().size(); ++i) {
      auto t = read_tensor_file(data + "/input_" + std::to_string(i) + ".pb");
      ASSERT_TRUE(t.ok()) << t.status().to_string();
      inputs.push_back(std::move(t).value());
    }
    for (std::size_t i = 0; i < (*model)->outputs().size(); ++i) {
      auto t = read_tensor_file(data + "/output_" + std::to_string(i) + ".pb");
      ASSERT_TRUE(t.ok()) << t.status().to_string();
      expected.push_back(std::move(t).value());
    }
    std::vector<std::vector<float>> outputs;
    for (const Tensor& e : expected) outputs.emplace_back(e.data.size());
    std::vector<std::span<const float>> in;
    for (const Tensor& t : inputs) in.emplace_back(t.data);
    std::vector<std::span<float>> out;
    for (auto& o : outputs) out.emplace_back(o);
    const Status s = session.run(in, out);
    ASSERT_TRUE(s.ok()) << s.to_string();
    for (std::size_t i = 0; i < outputs.size(); ++i) {
      long worst = -1;
      // The ONNX backend test tolerances.
      EXPECT_TRUE(all_close(outputs[i], expected[i].data, 1e-3, 1e-7, &worst))
          << c.name << " output " << i << " element " << worst << ": " << (worst >= 0 ? outputs[i][worst] : 0.0f)
          << " vs " << (worst >= 0 ? expected[i].data[worst] : 0.0f);
    }
  }
  EXPECT_GT(sets, 0);
}

INSTANTIATE_TEST_SUITE_P(LibonnxTestdata, Conformance, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string n = info.param.suite == "node" ? "node_" : "torch_";
                           return n + info.param.name.substr(5);
                         });

TEST(Conformance, TheTestDataIsInstalled) {
  ASSERT_TRUE(fs::exists(kData + "/node/test_gemm_default_matrix_bias/model.onnx"))
      << "libonnx-testdata is missing: run scripts/setup";
  EXPECT_GE(cases().size(), 60u);
}

}  // namespace
}  // namespace agv
