#!/usr/bin/env bash
# Instructions per Planner::decide() call in each decide benchmark, counted
# by valgrind's callgrind. Unlike wall time a count does not drift with a
# shared machine's load, so two builds compare to the instruction on a noisy
# VM. Instructions are not time (a division or a cache miss costs more than
# an add): the timings stay `agv bench runtime`'s.
# Usage: scripts/compare/decide_instructions.sh [path/to/agv]
set -euo pipefail
cd "$(dirname "$0")/../.."
bash scripts/setup-compare
agv="${1:-build/bin/agv}"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# valgrind runs no AVX-512 code: the AVX2 kernels at most (AGV_MAX_CPU_ISA),
# on any host, so counts compare across hosts too.
export AGV_MAX_CPU_ISA=avx2
for bench in decide/360 decide/360/turn decide/360/long-route; do
  valgrind --tool=callgrind --callgrind-out-file="$out/cg" "$agv" bench runtime --min-time 0.01 \
    --benchmark-args="--benchmark_filter=^${bench}\$" >/dev/null 2>&1
  # The caller tree: the benchmark's lines "<cost> < BM_Decide (<calls>x)"
  # above the line "* Planner::decide(scan, ...)" give cost and call count.
  callgrind_annotate --threshold=100 --tree=caller "$out/cg" | /usr/bin/python3 -c '
import re, sys
bench = sys.argv[1]
lines = sys.stdin.read().splitlines()
for i, line in enumerate(lines):
    if "*" in line and "Planner::decide(std::span<float const" in line:
        j = i - 1
        while j >= 0 and "<" in lines[j]:
            m = re.match(r"\s*([\d,]+) .*<.*BM_Decide.*\(([\d,]+)x\)", lines[j])
            if m:
                cost, calls = (int(g.replace(",", "")) for g in m.groups())
                print(f"{bench}: {cost / calls:,.0f} instructions per call ({calls} calls)")
            j -= 1
' "$bench"
done
