#!/usr/bin/env bash
# DDS Security on: an authenticated trainer's update reaches an authenticated
# vehicle; a participant without a valid identity reaches nobody, even with a
# correctly signed model, and receives nothing from the secured trainer.
set -euo pipefail
agv="$1"; src="$2"
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
bash "$src/scripts/dds-security" "$work/sec" trainer vehicle-1 >/dev/null 2>&1
"$agv" keygen --out "$work/k" >/dev/null
domain=$(( (RANDOM % 20) + 151 ))  # its own range (tests/CMakeLists.txt)
plain="file://$src/proto/cyclonedds-loopback.xml"
# The shipped model renumbered (vehicles only take versions above their own),
# before the vehicles start: stamping drives 40 validation scenes (slow under ASan).
"$agv" onnx stamp "$src/models/agv_actor.onnx" --out "$work/v500.onnx" --version 500 >/dev/null
"$agv" onnx stamp "$src/models/agv_actor.onnx" --out "$work/v600.onnx" --version 600 >/dev/null
# A short shadow trial (1 s at 10 Hz): this test is about who reaches whom.
CYCLONEDDS_URI="file://$work/sec/vehicle-1.xml" "$agv" vehicle --scenario paper-straight --trust "$work/k.pub" --domain $domain \
  --seconds 25 --realtime --json --shadow-decisions 10 > "$work/secure_vehicle.jsonl" 2>&1 &
CYCLONEDDS_URI="$plain" "$agv" vehicle --scenario paper-straight --trust "$work/k.pub" --domain $domain \
  --seconds 25 --realtime --json --shadow-decisions 10 > "$work/plain_vehicle.jsonl" 2>&1 &
sleep 2
# The intruder: no identity, but a validly signed model.
CYCLONEDDS_URI="$plain" "$agv" push "$work/v500.onnx" --key "$work/k.key" --domain $domain --version 500 --wait 8 >/dev/null
CYCLONEDDS_URI="file://$work/sec/trainer.xml" "$agv" push "$work/v600.onnx" --key "$work/k.key" --domain $domain \
  --version 600 --wait 12 >/dev/null
wait
echo "secure vehicle:"; grep -v '"episode"' "$work/secure_vehicle.jsonl"
echo "plain vehicle:"; grep -v '"episode"' "$work/plain_vehicle.jsonl"
grep -q '"event":"model_promoted".*"version":600' "$work/secure_vehicle.jsonl"
! grep -q '"version":500' "$work/secure_vehicle.jsonl"   # the intruder's update never arrived
! grep -q '"version":600' "$work/plain_vehicle.jsonl"    # the unauthenticated vehicle got nothing secured
grep -q '"version":500' "$work/plain_vehicle.jsonl"      # (the two unsecured participants do see each other)
