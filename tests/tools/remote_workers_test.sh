#!/usr/bin/env bash
# A training run fed only by two `agv worker` processes over DDS (no local
# workers), each signing its batches with its own key: the learner gets its
# data from them, pushes each export back, and the workers switch to the new
# actors. A third worker signs with a key the trainer does not trust: it is
# dropped and nothing of it is learned.
set -euo pipefail
agv="$1"; src="$2"
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
export CYCLONEDDS_URI="file://$src/proto/cyclonedds-loopback.xml"
domain=$(( (RANDOM % 20) + 131 ))  # its own range (tests/CMakeLists.txt)
cfg="$src/tests/learn/tiny.yaml"
"$agv" keygen --out "$work/k" >/dev/null
for w in 1 2 3; do
  "$agv" keygen --out "$work/w$w" >/dev/null
  "$agv" worker --config "$cfg" --trust "$work/k.pub" --domain "$domain" --seconds 60 --seed $w --batch 64 --id "w$w" \
    --key "$work/w$w.key" > "$work/w$w.out" 2> "$work/w$w.err" &
done
"$agv" train --config "$cfg" --out "$work/run" --threads 1 --local-workers 0 --remote-workers --domain "$domain" \
  --worker-key "$work/w1.pub" --worker-key "$work/w2.pub" \
  --publish-key "$work/k.key" --steps 1000 --json > "$work/train.json" 2> "$work/train.err"
kill -TERM $(jobs -p) 2>/dev/null || true
wait || true
cat "$work/train.json"
grep "remote worker" "$work/train.err"
cat "$work"/w*.out "$work"/w*.err
grep -q '"updates":1000' "$work/train.json"
# Both workers took at least one of the trainer's models.
grep -q "model_promoted" "$work/w1.err"
grep -q "model_promoted" "$work/w2.err"
# And both published transitions that the trainer learned from.
grep -Eq "published [1-9][0-9]* transitions" "$work/w1.out"
grep -Eq "published [1-9][0-9]* transitions" "$work/w2.out"
# The untrusted worker was dropped, the trusted ones were not.
grep -q "remote worker 'w3' dropped: refused batch .*signed by an unknown key" "$work/train.err"
grep "remote worker 'w1':" "$work/train.err" | grep -vq "dropped"
grep "remote worker 'w3':" "$work/train.err" | grep -q " 0 transitions"
