#!/usr/bin/env bash
# Installs agv_runtime into a temporary prefix, builds runtime/examples against
# the installed package (find_package(agv_runtime)), and runs it on a model.
set -euo pipefail
build_dir="$1"; source_dir="$2"; make_actor="$3"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --component Unspecified --prefix "$work/prefix" >/dev/null
cmake -S "$source_dir/runtime/examples" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" >/dev/null
"$make_actor" "$work/actor.onnx"
"$work/build/vehicle_loop" "$work/actor.onnx" | tee "$work/out.txt"
grep -q "tick 50" "$work/out.txt"
# The example links agv_runtime alone: no OpenCV, yaml-cpp or DDS in it.
if ldd "$work/build/vehicle_loop" | grep -Ei "opencv|yaml|ddsc|cholmod"; then
  echo "vehicle_loop links more than agv_runtime's dependencies" >&2
  exit 1
fi
