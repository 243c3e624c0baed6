// The dense-layer kernels at batch 1, written once for every vector
// instruction set: matvec.cpp includes this file once per set, after
// defining
//   AGV_KERNEL_TARGET  the target attribute of the set ("avx512f")
//   AGV_KERNEL_NS      the namespace the kernels land in
//   AGV_KERNEL_OPS     a namespace with the set's vector type Vec, mask type
//                      Mask, kWidth floats per Vec, and zero(), set1(x),
//                      load(p), fmadd(a, b, c), sum(v), mask(count) (the first
//                      `count` lanes), load(p, m) and store(p, m, v) masked.
// Wide layers: y += x_k W[:, k] a block of V vectors of rows at a time, the
// accumulators in registers over all of k (weights packed block by block,
// each block's columns one after the other). Narrow ones: a dot product a row.
namespace AGV_KERNEL_NS {

using namespace AGV_KERNEL_OPS;

// Outputs [n0, n0 + kWidth V); unless Full, the last vector is masked by
// `last`. Full blocks load without masks in the loop over k: a masked load
// costs more than a plain one on some CPUs (AVX2's vmaskmovps on AMD Zen).
template <int V, bool Full>
__attribute__((target(AGV_KERNEL_TARGET), always_inline)) inline Vec load_v(const float* p, int v, Mask last) {
  return Full || v < V - 1 ? load(p) : load(p, last);
}

template <int V, bool Full>
__attribute__((target(AGV_KERNEL_TARGET))) void columns(const PackedMatVec& m, const float* x, float* y, int n0, Mask last) {
  Vec acc[V];
  for (int v = 0; v < V; ++v) acc[v] = m.b.empty() ? zero() : load_v<V, Full>(m.b.data() + n0 + kWidth * v, v, last);
  const int height = std::min(m.block, m.N - n0);
  const float* col = m.w.data() + static_cast<std::size_t>(n0) * m.K;  // the block's first column
  for (int k = 0; k < m.K; ++k, col += height) {
    const Vec xk = set1(x[k]);
    for (int v = 0; v < V; ++v) acc[v] = fmadd(xk, load_v<V, Full>(col + kWidth * v, v, last), acc[v]);
  }
  for (int v = 0; v < V; ++v) {
    if (Full || v < V - 1) store(y + n0 + kWidth * v, acc[v]);
    else store(y + n0 + kWidth * v, last, acc[v]);
  }
}

__attribute__((target(AGV_KERNEL_TARGET))) void by_rows(const PackedMatVec& m, const float* x, float* y) {
  for (int n = 0; n < m.N; ++n) {
    const float* row = m.w.data() + static_cast<std::size_t>(n) * m.K;
    Vec a0 = zero(), a1 = zero();
    int k = 0;
    for (; k + 2 * kWidth <= m.K; k += 2 * kWidth) {
      a0 = fmadd(load(row + k), load(x + k), a0);
      a1 = fmadd(load(row + k + kWidth), load(x + k + kWidth), a1);
    }
    for (; k < m.K; k += kWidth) {
      const Mask rest = mask(m.K - k);
      a0 = fmadd(load(row + k, rest), load(x + k, rest), a0);
    }
    y[n] = sum(a0) + sum(a1) + (m.b.empty() ? 0.0f : m.b[n]);
  }
}

__attribute__((target(AGV_KERNEL_TARGET))) void run(const PackedMatVec& m, const float* x, float* y) {
  if (m.by_rows) return by_rows(m, x, y);
  int n0 = 0;
  for (; n0 + 8 * kWidth <= m.N; n0 += 8 * kWidth) columns<8, true>(m, x, y, n0, mask(kWidth));
  const int rest = m.N - n0;
  if (rest == 0) return;
  const Mask last = mask(rest % kWidth == 0 ? kWidth : rest % kWidth);
  switch ((rest + kWidth - 1) / kWidth) {
    case 1: return columns<1, false>(m, x, y, n0, last);
    case 2: return columns<2, false>(m, x, y, n0, last);
    case 3: return columns<3, false>(m, x, y, n0, last);
    case 4: return columns<4, false>(m, x, y, n0, last);
    case 5: return columns<5, false>(m, x, y, n0, last);
    case 6: return columns<6, false>(m, x, y, n0, last);
    case 7: return columns<7, false>(m, x, y, n0, last);
    default: return columns<8, false>(m, x, y, n0, last);
  }
}

}  // namespace AGV_KERNEL_NS
