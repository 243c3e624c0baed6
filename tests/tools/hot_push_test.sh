#!/usr/bin/env bash
# End to end over real DDS on loopback: a trainer hot-pushes each export to a
# running vehicle; a tampered and an unsigned push are refused with reasons;
# the vehicle keeps driving throughout. (Tampered bytes, downgrades and the
# other reasons are covered over the wire by agv_dds_tests.)
set -euo pipefail
agv="$1"; src="$2"; make_actor="$3"
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
export CYCLONEDDS_URI="file://$src/proto/cyclonedds-loopback.xml"
domain=$(( (RANDOM % 20) + 111 ))  # its own range (tests/CMakeLists.txt)
"$agv" keygen --out "$work/trainer" >/dev/null
"$agv" keygen --out "$work/intruder" >/dev/null
"$make_actor" "$work/start.onnx"
"$agv" vehicle --scenario random --model "$work/start.onnx" --trust "$work/trainer.pub" --domain "$domain" --seconds 40 --json --realtime \
  > "$work/vehicle.jsonl" 2>"$work/vehicle.err" &
vehicle=$!
sleep 1
# Train briefly with the tiny config: an export (and a push) every 50 updates.
"$agv" train --config "$src/tests/learn/tiny.yaml" --out "$work/run" --threads 1 --steps 150 \
  --publish-key "$work/trainer.key" --domain "$domain" >/dev/null 2>&1
# An update signed by a key the vehicle does not trust.
# ... and agv push says it was not taken (exit 1).
"$agv" onnx stamp "$work/run/actor.onnx" --out "$work/v1000.onnx" --version 1000 >/dev/null
if "$agv" push "$work/v1000.onnx" --key "$work/intruder.key" --domain "$domain" --wait 1 >/dev/null 2>&1; then
  echo "the vehicle took an update signed by an untrusted key"; exit 1
fi
sleep 4  # the last shadow trial ends
# The fleet view: the vehicle, its model, and what it did with every update.
"$agv" fleet --domain "$domain" --json --wait 1 > "$work/fleet.json"
cat "$work/fleet.json"
kill -TERM $vehicle
wait $vehicle || true
grep -v "\"event\":\"episode\"" "$work/vehicle.jsonl"
promoted=$(grep -c '"event":"model_promoted"' "$work/vehicle.jsonl" || true)
rejected_key=$(grep -c '"reason":"unsigned_or_unknown_key"' "$work/vehicle.jsonl" || true)
episodes=$(grep -c '"event":"episode"' "$work/vehicle.jsonl" || true)
echo "promoted=$promoted rejected_unknown_key=$rejected_key episodes=$episodes"
# The vehicle starts on a version-1 model, so the run's version 1 is a
# downgrade; versions 2 and 3 pass verification and go into shadow (3 s at
# 10 Hz); version 3 arrives during 2's trial and is the one promoted.
[ "$promoted" -ge 1 ]
grep -q '"event":"model_shadow"' "$work/vehicle.jsonl"
grep -q '"reason":"downgrade"' "$work/vehicle.jsonl"
[ "$rejected_key" -ge 1 ]      # the intruder's update is refused
grep -q '"event":"stopped"' "$work/vehicle.jsonl"
grep '"event":"stopped"' "$work/vehicle.jsonl" | grep -q '"model_version":3'
grep -q '"model_version":3' "$work/fleet.json"
grep -q '"vehicle_id":"vehicle-1"' "$work/fleet.json"
grep -q '"rejected":2' "$work/fleet.json"   # the downgrade and the intruder's
grep -q '"last_reason":"unsigned_or_unknown_key"' "$work/fleet.json"
