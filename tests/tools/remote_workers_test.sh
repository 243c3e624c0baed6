#!/usr/bin/env bash
# A training run fed only by two `agv worker` processes over DDS (no local
# workers): the learner gets its data from them, pushes each export back, and
# the workers switch to the new actors.
set -euo pipefail
agv="$1"; src="$2"
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
export CYCLONEDDS_URI="file://$src/proto/cyclonedds-loopback.xml"
domain=$(( (RANDOM % 200) + 1 ))
cfg="$src/tests/learn/tiny.yaml"
"$agv" keygen --out "$work/k" >/dev/null
for w in 1 2; do
  "$agv" worker --config "$cfg" --trust "$work/k.pub" --domain "$domain" --seconds 60 --seed $w --batch 64 --id "w$w" \
    > "$work/w$w.out" 2> "$work/w$w.err" &
done
"$agv" train --config "$cfg" --out "$work/run" --threads 1 --local-workers 0 --remote-workers --domain "$domain" \
  --publish-key "$work/k.key" --steps 1000 --json > "$work/train.json" 2>/dev/null
kill -TERM $(jobs -p) 2>/dev/null || true
wait || true
cat "$work/train.json"
cat "$work"/w*.out "$work"/w*.err
grep -q '"updates":1000' "$work/train.json"
# Both workers took at least one of the trainer's models.
grep -q "model_promoted" "$work/w1.err"
grep -q "model_promoted" "$work/w2.err"
# And both published transitions that the trainer learned from.
grep -Eq "published [1-9][0-9]* transitions" "$work/w1.out"
grep -Eq "published [1-9][0-9]* transitions" "$work/w2.out"
