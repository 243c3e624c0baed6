#pragma once
// The learner's batched products on AVX-512 CPUs: C += op(A) op(B) in single
// precision, column-major like BLAS, one thread. OpenBLAS picks its kernels
// once per process from the CPU (or from OPENBLAS_CORETYPE, which some hosts
// pin to Haswell's AVX2 kernels for CPUs it does not know), so on such a host
// it leaves half of each FMA unit idle; this kernel uses the full 512-bit
// width wherever the CPU has it, whatever the environment says. mlp.cpp takes
// it when gemm_avx512_available() and OpenBLAS otherwise; with the learner's
// `products: bf16` it takes gemm_avx512_bf16 where the CPU has AVX512_BF16.
namespace agv::learn {

// Whether this CPU (and its operating system) runs AVX-512F code.
bool gemm_avx512_available();

// C (m x n, leading dimension ldc) += op(A) op(B), where op(A) is m x k and
// op(B) is k x n; ta / tb: A / B is stored transposed (as in cblas_sgemm with
// CblasColMajor and alpha = beta = 1). Only call it when available. Packing
// buffers are kept per thread and grow to the largest product seen, so a
// learner's steady state allocates nothing.
void gemm_avx512(bool ta, bool tb, int m, int n, int k, const float* a, int lda, const float* b, int ldb, float* c, int ldc);

// Whether this CPU also has AVX512_BF16 (VDPBF16PS), with BW and VL.
bool gemm_avx512_bf16_available();

// The same product with op(A) and op(B) rounded to bfloat16 (8 bits of
// mantissa, to nearest even) and every sum kept in single precision: twice
// the products per instruction. The operands are what rounding touches, not
// the weights the caller keeps (mixed precision: fp32 master weights). Only
// call it when gemm_avx512_bf16_available().
void gemm_avx512_bf16(bool ta, bool tb, int m, int n, int k, const float* a, int lda, const float* b, int ldb, float* c, int ldc);

}  // namespace agv::learn
