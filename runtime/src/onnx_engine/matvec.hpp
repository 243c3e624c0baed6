#pragma once
// y = W x + b for one row: the actor's layers (a folded Gemm at batch 1),
// with W packed once at load for the kernel of the CPU found then:
// AVX-512, AVX2 + FMA, or portable (Eigen). One binary runs on AVX2-only
// vehicle computers and uses AVX-512 where the CPU has it.
//
// Wide layers (N >= 16) are computed as y += x_k W[:, k], a block of rows at
// a time with its accumulators in registers across all of k, and packed
// block by block (each block's columns one after the other), so a block
// streams through contiguous memory; narrow ones (the 4 outputs) row by
// row, as dot products.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "agv/status.hpp"
#include "cpu_isa.hpp"

namespace agv::onnx_rt {

// "auto" (the best this CPU runs, under AGV_MAX_CPU_ISA: cpu_isa.hpp),
// "avx512", "avx2" or "portable"; a named one the CPU lacks (or the cap
// forbids) is refused, and so is every one under an invalid cap.
Result<CpuIsa> matvec_isa(const std::string& wanted);

struct PackedMatVec {
  CpuIsa isa = CpuIsa::portable;
  int N = 0, K = 0;
  bool by_rows = false;
  int block = 0;         // rows per block (the kernel's register tile), by columns
  std::vector<float> w;  // N x K: blocks of `block` rows, each by columns; or by rows
  std::vector<float> b;  // N, or empty: no bias

  void run(const float* x, float* y) const;
};

// W: N x K, b: N or empty.
PackedMatVec pack_matvec(const Eigen::MatrixXf& W, const Eigen::VectorXf& b, CpuIsa isa);

}  // namespace agv::onnx_rt
