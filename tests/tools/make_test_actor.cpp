// Writes a small actor ONNX file with the default vehicle contract (random
// weights, seeded), for tests that need a model file: make_test_actor OUT.onnx
#include <cstdio>
#include <random>

#include "export/actor_export.hpp"
#include "files/atomic_file.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  agv::exporter::ActorExport a;
  std::mt19937 gen(11);
  std::normal_distribution<float> n(0.0f, 0.3f);
  const int sizes[] = {a.spec.size(), 32, a.action.size()};
  for (int i = 0; i < 2; ++i) {
    agv::exporter::DenseLayer L;
    L.weight = Eigen::MatrixXf::NullaryExpr(sizes[i + 1], sizes[i], [&] { return n(gen); });
    L.bias = Eigen::VectorXf::NullaryExpr(sizes[i + 1], [&] { return n(gen); });
    L.activation = i == 1 ? agv::exporter::Activation::tanh : agv::exporter::Activation::relu;
    a.layers.push_back(L);
  }
  auto bytes = agv::exporter::export_actor(a);
  if (!bytes.ok() || !agv::files::write_file_atomic(argv[1], *bytes).ok()) {
    std::fprintf(stderr, "make_test_actor: cannot write %s\n", argv[1]);
    return 1;
  }
  return 0;
}
