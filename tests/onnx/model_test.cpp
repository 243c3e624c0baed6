// The runtime's ONNX engine on models written by the trainer's exporter, and
// on hand-broken models: every rejection is a typed status naming the node.
#include <gtest/gtest.h>
#include <onnx/onnx_pb.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <thread>

#include "agv/testing/alloc_counter.hpp"
#include "agv/onnx_model.hpp"
#include "export/mlp_onnx.hpp"
#include "files/atomic_file.hpp"

namespace agv {
namespace {

exporter::MlpModel random_mlp(std::vector<int> sizes, std::uint32_t seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<float> n(0.0f, 0.5f);
  exporter::MlpModel m;
  for (std::size_t i = 0; i + 1 < sizes.size(); ++i) {
    exporter::DenseLayer L;
    L.weight = Eigen::MatrixXf::NullaryExpr(sizes[i + 1], sizes[i], [&] { return n(gen); });
    L.bias = Eigen::VectorXf::NullaryExpr(sizes[i + 1], [&] { return n(gen); });
    L.activation = i + 2 == sizes.size() ? exporter::Activation::tanh : exporter::Activation::relu;
    m.layers.push_back(std::move(L));
  }
  m.metadata["agv.model_version"] = "7";
  return m;
}

Eigen::VectorXf reference_forward(const exporter::MlpModel& m, Eigen::VectorXf x) {
  for (const auto& L : m.layers) {
    x = L.weight * x + L.bias;
    if (L.activation == exporter::Activation::relu) x = x.cwiseMax(0.0f);
    if (L.activation == exporter::Activation::tanh) x = x.array().tanh().matrix();
  }
  return x;
}

std::span<const std::uint8_t> as_bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

TEST(OnnxModel, ExportedMlpRunsLikeTheReference) {
  const auto m = random_mlp({48, 64, 64, 4}, 1);
  const auto bytes = exporter::mlp_to_onnx(m);
  ASSERT_TRUE(bytes.ok());
  auto model = CompiledModel::load_bytes(as_bytes(*bytes));
  ASSERT_TRUE(model.ok()) << model.status().to_string();
  EXPECT_EQ((*model)->inputs().at(0).shape, (std::vector<std::int64_t>{1, 48}));
  EXPECT_EQ((*model)->outputs().at(0).shape, (std::vector<std::int64_t>{1, 4}));
  EXPECT_EQ((*model)->operators(), (std::vector<std::string>{"Gemm", "Relu", "Gemm", "Relu", "Gemm", "Tanh"}));
  EXPECT_EQ((*model)->parameter_count(), 48 * 64 + 64 + 64 * 64 + 64 + 64 * 4 + 4);
  EXPECT_EQ((*model)->metadata().at("agv.model_version"), "7");
  EXPECT_EQ((*model)->opset(), 13);
  Session session(*model);
  std::mt19937 gen(2);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXf x = Eigen::VectorXf::NullaryExpr(48, [&] { return u(gen); });
    std::vector<float> y(4);
    ASSERT_TRUE(session.run(std::span<const float>(x.data(), 48), y).ok());
    const Eigen::VectorXf ref = reference_forward(m, x);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(y[i], ref(i), 1e-5);
  }
}

// Every kernel set this CPU has gives the reference's result for layer sizes
// around its vector widths and register tiles (tails of 1..15 rows, blocks of
// 64 and 128, narrow outputs as dot products), and allocates nothing.
TEST(OnnxModel, EveryKernelSetRunsLikeTheReference) {
  const std::vector<std::vector<int>> shapes = {{48, 128, 128, 4}, {7, 1, 3}, {16, 17, 15, 2}, {33, 64, 65, 5},
                                                {100, 129, 200, 16}, {5, 257, 31, 1}, {64, 256, 256, 4}};
  int tried = 0;
  for (const char* kernels : {"auto", "avx512", "avx2", "portable"}) {
    if (!kernels_available(kernels)) continue;
    ++tried;
    LoadOptions opts;
    opts.kernels = kernels;
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      const auto m = random_mlp(shapes[i], static_cast<std::uint32_t>(10 + i));
      auto model = CompiledModel::load_bytes(as_bytes(*exporter::mlp_to_onnx(m)), opts);
      ASSERT_TRUE(model.ok()) << kernels << ": " << model.status().to_string();
      Session session(*model);
      std::mt19937 gen(static_cast<std::uint32_t>(i));
      std::uniform_real_distribution<float> u(-1, 1);
      const int in = shapes[i].front(), out = shapes[i].back();
      Eigen::VectorXf x = Eigen::VectorXf::NullaryExpr(in, [&] { return u(gen); });
      std::vector<float> y(static_cast<std::size_t>(out));
      const std::size_t before = testing::allocations();
      ASSERT_TRUE(session.run(std::span<const float>(x.data(), static_cast<std::size_t>(in)), y).ok());
      EXPECT_EQ(testing::allocations() - before, 0u) << kernels;
      const Eigen::VectorXf ref = reference_forward(m, x);
      for (int j = 0; j < out; ++j) EXPECT_NEAR(y[static_cast<std::size_t>(j)], ref(j), 1e-4) << kernels << " shape " << i << " output " << j;
    }
  }
  EXPECT_GE(tried, 2);  // auto and portable run everywhere
  LoadOptions bad;
  bad.kernels = "sse9";
  auto refused = CompiledModel::load_bytes(as_bytes(*exporter::mlp_to_onnx(random_mlp({4, 4}, 1))), bad);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("expected auto, avx512, avx2 or portable"), std::string::npos) << refused.status().message();
}

TEST(OnnxModel, RunAllocatesNothing) {
  auto model = CompiledModel::load_bytes(as_bytes(*exporter::mlp_to_onnx(random_mlp({64, 256, 256, 4}, 3))));
  ASSERT_TRUE(model.ok());
  Session session(*model);
  std::vector<float> x(64, 0.1f), y(4);
  ASSERT_TRUE(session.run(x, y).ok());
  const std::size_t before = testing::allocations();
  Eigen::internal::set_is_malloc_allowed(false);  // Eigen asserts on any heap use
  for (int i = 0; i < 100; ++i) {
    x[i % 64] += 0.01f;
    const Status s = session.run(x, y);
    if (!s.ok()) ADD_FAILURE() << s.to_string();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(testing::allocations() - before, 0u);
}

TEST(OnnxModel, OneModelManySessionsAcrossThreads) {
  auto model = CompiledModel::load_bytes(as_bytes(*exporter::mlp_to_onnx(random_mlp({16, 32, 3}, 4))));
  ASSERT_TRUE(model.ok());
  std::vector<float> x(16, 0.3f), y0(3), y1(3);
  Session a(*model);
  ASSERT_TRUE(a.run(x, y0).ok());
  std::thread t([&] {
    Session b(*model);
    for (int i = 0; i < 1000; ++i) (void)b.run(x, y1);
  });
  for (int i = 0; i < 1000; ++i) (void)a.run(x, y0);
  t.join();
  EXPECT_EQ(y0, y1);
}

TEST(OnnxModel, RejectsBadRunBuffers) {
  auto model = CompiledModel::load_bytes(as_bytes(*exporter::mlp_to_onnx(random_mlp({8, 4}, 5))));
  Session s(*model);
  std::vector<float> x(7), y(4), big(5);
  EXPECT_EQ(s.run(x, y).code(), StatusCode::invalid_argument);
  std::vector<float> x8(8);
  EXPECT_FALSE(s.run(x8, big).ok());
}

TEST(OnnxModel, TheExportPassesOnnxChecker) {
  const std::string path = ::testing::TempDir() + "/agv_checker_model.onnx";
  ASSERT_TRUE(files::write_file_atomic(path, *exporter::mlp_to_onnx(random_mlp({52, 64, 64, 4}, 6))).ok());
  const std::string cmd = "/usr/bin/python3 -c \"import onnx; onnx.checker.check_model(onnx.load('" + path + "'))\"";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << "onnx.checker refused the exported model (python3-onnx installed?)";
}

// A model exported with a named batch dimension (as torch.onnx.export with
// dynamic_axes writes it) binds the batch at load and runs N states at once,
// each row as the reference computes it.
TEST(OnnxModel, ADynamicBatchExportRunsABatchOfNLikeTheReference) {
  auto m = random_mlp({48, 128, 128, 4}, 11);
  m.batch_dim = "N";
  const auto bytes = exporter::mlp_to_onnx(m);
  ASSERT_TRUE(bytes.ok());
  LoadOptions opts;
  opts.dims = {{"N", 32}};
  auto batched = CompiledModel::load_bytes(as_bytes(*bytes), opts);
  ASSERT_TRUE(batched.ok()) << batched.status().to_string();
  EXPECT_EQ((*batched)->inputs().at(0).shape, (std::vector<std::int64_t>{32, 48}));
  EXPECT_EQ((*batched)->inputs().at(0).dim_params, (std::vector<std::string>{"N", ""}));
  EXPECT_EQ((*batched)->outputs().at(0).shape, (std::vector<std::int64_t>{32, 4}));
  auto single = CompiledModel::load_bytes(as_bytes(*bytes));  // unbound: a batch of 1
  ASSERT_TRUE(single.ok());
  EXPECT_EQ((*single)->inputs().at(0).shape, (std::vector<std::int64_t>{1, 48}));

  std::mt19937 gen(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> x(32 * 48), y(32 * 4), y1(4);
  for (float& v : x) v = u(gen);
  Session batch(*batched), one(*single);
  ASSERT_TRUE(batch.run(x, y).ok());
  for (int r = 0; r < 32; ++r) {
    const Eigen::VectorXf want = reference_forward(m, Eigen::Map<const Eigen::VectorXf>(x.data() + 48 * r, 48));
    ASSERT_TRUE(one.run(std::span<const float>(x.data() + 48 * r, 48), y1).ok());
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(y[4 * r + k], want[k], 1e-5f) << "row " << r;
      EXPECT_NEAR(y1[k], want[k], 1e-5f) << "row " << r;
    }
  }
  std::vector<float> short_x(31 * 48);
  EXPECT_EQ(batch.run(short_x, y).code(), StatusCode::invalid_argument) << "a batch of 32 needs 32 rows";
  opts.dims = {{"N", 0}};
  EXPECT_FALSE(CompiledModel::load_bytes(as_bytes(*bytes), opts).ok()) << "a batch of 0 is refused";

  const std::string path = ::testing::TempDir() + "/agv_dynamic_batch.onnx";
  ASSERT_TRUE(files::write_file_atomic(path, *bytes).ok());
  const std::string cmd = "/usr/bin/python3 -c \"import onnx; m = onnx.load('" + path +
                          "'); onnx.checker.check_model(m, full_check=True); assert m.graph.input[0].type.tensor_type.shape.dim[0].dim_param == 'N'\"";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << "onnx.checker refused the dynamic-batch export";
}

// --- rejections ---------------------------------------------------------------

onnx::ModelProto base_model() {
  onnx::ModelProto p;
  EXPECT_TRUE(p.ParseFromString(*exporter::mlp_to_onnx(random_mlp({4, 3, 2}, 7))));
  return p;
}

Status load(const onnx::ModelProto& p, const LoadOptions& opts = {}) {
  std::string bytes;
  p.SerializeToString(&bytes);
  return CompiledModel::load_bytes(as_bytes(bytes), opts).status();
}

void expect_rejected(const Status& s, StatusCode code, const std::string& fragment) {
  EXPECT_EQ(s.code(), code) << s.to_string();
  EXPECT_NE(s.message().find(fragment), std::string::npos) << s.to_string();
}

TEST(OnnxValidation, UnsupportedOperatorNamesTheNode) {
  auto p = base_model();
  p.mutable_graph()->mutable_node(1)->set_op_type("Softmax");
  expect_rejected(load(p), StatusCode::unsupported, "node 1 'act0' (Softmax)");
}

TEST(OnnxValidation, UnsupportedAttributeAndDtype) {
  auto p = base_model();
  auto* a = p.mutable_graph()->mutable_node(0)->add_attribute();
  a->set_name("fancy");
  a->set_type(onnx::AttributeProto::INT);
  expect_rejected(load(p), StatusCode::unsupported, "attribute 'fancy'");
  auto q = base_model();
  q.mutable_graph()->mutable_initializer(0)->set_data_type(onnx::TensorProto::DOUBLE);
  expect_rejected(load(q), StatusCode::unsupported, "only float32");
  auto r = base_model();
  r.mutable_graph()->mutable_input(0)->mutable_type()->mutable_tensor_type()->set_elem_type(onnx::TensorProto::INT64);
  expect_rejected(load(r), StatusCode::unsupported, "graph input 'state'");
}

TEST(OnnxValidation, ADeclaredOutputShapeMustBeTheComputedOne) {
  auto p = base_model();  // computes [1, 2]
  p.mutable_graph()->mutable_output(0)->mutable_type()->mutable_tensor_type()->mutable_shape()->mutable_dim(1)->set_dim_value(5);
  expect_rejected(load(p), StatusCode::mismatch, "graph output 'action': declares shape [1, 5] but computes [1, 2]");
  auto q = base_model();  // a named (symbolic) dimension matches any size
  q.mutable_graph()->mutable_output(0)->mutable_type()->mutable_tensor_type()->mutable_shape()->mutable_dim(0)->set_dim_param("N");
  EXPECT_TRUE(load(q).ok());
}

TEST(OnnxValidation, ShapeMismatchAlongTheGraph) {
  auto p = base_model();
  // The second Gemm's weight: claim 2 x 5 instead of 2 x 3.
  auto* w = p.mutable_graph()->mutable_initializer(2);
  w->set_dims(1, 5);
  w->set_raw_data(std::string(2 * 5 * sizeof(float), '\0'));
  expect_rejected(load(p), StatusCode::mismatch, "node 2 'fc1' (Gemm)");
}

TEST(OnnxValidation, UnknownInputsAndCycles) {
  auto p = base_model();
  p.mutable_graph()->mutable_node(0)->set_input(0, "nowhere");
  expect_rejected(load(p), StatusCode::invalid_argument, "'nowhere' is not defined");
  // A cycle: the first node reads the last node's output.
  auto q = base_model();
  q.mutable_graph()->mutable_node(0)->set_input(0, "action");
  expect_rejected(load(q), StatusCode::invalid_argument, "node 0");
  auto r = base_model();
  r.mutable_graph()->mutable_output(0)->set_name("missing_output");
  expect_rejected(load(r), StatusCode::invalid_argument, "never produced");
}

TEST(OnnxValidation, NonFiniteWeights) {
  auto p = base_model();
  auto* w = p.mutable_graph()->mutable_initializer(0);
  std::string raw = w->raw_data();
  const float nan = std::nanf("");
  std::memcpy(raw.data() + 4, &nan, 4);
  w->set_raw_data(raw);
  expect_rejected(load(p), StatusCode::invalid_argument, "non-finite weight in 'fc0.weight'");
}

TEST(OnnxValidation, TruncatedAndForeignBytes) {
  std::string bytes = *exporter::mlp_to_onnx(random_mlp({4, 3, 2}, 8));
  for (std::size_t cut : {bytes.size() / 2, bytes.size() - 3, std::size_t{7}}) {
    const Status s = CompiledModel::load_bytes(as_bytes(bytes.substr(0, cut))).status();
    EXPECT_FALSE(s.ok()) << "cut at " << cut;
  }
  const std::string png = "\x89PNG\r\n\x1a\n garbage that is not a protobuf \xff\xff\xff\xff";
  EXPECT_EQ(CompiledModel::load_bytes(as_bytes(png)).status().code(), StatusCode::parse_error);
  EXPECT_FALSE(CompiledModel::load_bytes({}).ok());
  EXPECT_EQ(CompiledModel::load_file("/no/such/model.onnx").status().code(), StatusCode::io_error);
}

TEST(OnnxValidation, AbsurdSizesAreRefusedBeforeAllocating) {
  auto p = base_model();
  auto* w = p.mutable_graph()->mutable_initializer(0);
  w->set_dims(0, 1000000);
  w->set_dims(1, 1000000);  // 1e12 floats claimed, a few bytes present
  expect_rejected(load(p), StatusCode::out_of_range, "element limit");
  auto q = base_model();
  LoadOptions small;
  small.max_model_bytes = 16;
  expect_rejected(load(q, small), StatusCode::out_of_range, "bytes exceed");
  auto r = base_model();
  r.mutable_graph()->mutable_input(0)->mutable_type()->mutable_tensor_type()->mutable_shape()->mutable_dim(1)->set_dim_value(-4);
  expect_rejected(load(r), StatusCode::unsupported, "dimension -4");
}

TEST(OnnxValidation, IrAndOpsetRanges) {
  auto p = base_model();
  p.set_ir_version(99);
  expect_rejected(load(p), StatusCode::unsupported, "IR version 99");
  auto q = base_model();
  q.mutable_opset_import(0)->set_version(3);
  expect_rejected(load(q), StatusCode::unsupported, "opset 3");
  auto r = base_model();
  r.mutable_graph()->mutable_node(0)->set_domain("com.microsoft");
  expect_rejected(load(r), StatusCode::unsupported, "domain 'com.microsoft'");
}

TEST(OnnxValidation, RawDataOfTheWrongLength) {
  auto p = base_model();
  auto* b = p.mutable_graph()->mutable_initializer(1);
  b->set_raw_data(b->raw_data().substr(0, 5));
  expect_rejected(load(p), StatusCode::invalid_argument, "raw bytes");
}

}  // namespace
}  // namespace agv
