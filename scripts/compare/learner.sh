#!/usr/bin/env bash
# Learner updates per second, agv-tentacle (Eigen) and PyTorch side by side in
# one run, same network sizes, both on one thread: prints both and the ratio.
# PRODUCTS=bf16 (or bf16-backward) times ours with the products in bfloat16
# (learner.products; CPUs with AVX512_BF16 only), PyTorch in fp32 as always.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash scripts/setup-compare
hidden="${1:-128}"; batch="${2:-256}"
case "${PRODUCTS:-fp32}" in
  fp32) filter='learner/ddpg/' ;;
  bf16 | bf16-backward) filter="learner/ddpg-${PRODUCTS}/" ;;
  *) echo "PRODUCTS must be fp32, bf16 or bf16-backward" >&2; exit 2 ;;
esac
ours=$(build/bin/agv bench learner --hidden "$hidden" --batch "$batch" --json --min-time 5 \
         --benchmark-args=--benchmark_filter="$filter" | /usr/bin/python3 -c \
         "import json,sys; b=json.load(sys.stdin)['benchmarks']; print(b[0]['updates_per_s'] if b else sys.exit('no such benchmark on this CPU'))")
theirs=$(OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 /usr/bin/python3 scripts/compare/torch_ddpg_update.py --hidden "$hidden" --batch "$batch" | \
         /usr/bin/python3 -c "import json,sys; print(json.load(sys.stdin)['updates_per_s'])")
/usr/bin/python3 - "$ours" "$theirs" "$hidden" "$batch" <<'PY'
import sys
ours, theirs, h, b = float(sys.argv[1]), float(sys.argv[2]), sys.argv[3], sys.argv[4]
print(f"DDPG update, hidden {h}x{h}, batch {b}, one thread: agv {ours:.0f}/s, PyTorch {theirs:.0f}/s, ratio {ours/theirs:.2f}x")
PY
