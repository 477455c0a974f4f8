#!/bin/bash
# Standing push recovery over 20, 30 and 40 N s from sixteen directions 22.5 deg apart
# (the 48 pushes of tests/stepping_recovery.rs) for a model; prints how many were
# recovered and which fell.
# usage: scripts/push_scan.sh [MODEL.urdf]
set -e
cd "$(dirname "$0")/.."
cargo build --release -q
model=${1:-urdf/humanoid3d.urdf}
recovered=0; fell=""
for ns in 20 30 40; do
  for k in $(seq 0 15); do
    deg=$(python3 -c "print(22.5 * $k)")
    r=$(target/release/gaitlab push --model "$model" --impulse "$ns" --direction "$deg" --json |
      python3 -c 'import json,sys; d=json.load(sys.stdin); print(int(d["recovered"]), int(d["fell"]))')
    set -- $r
    recovered=$((recovered + $1))
    if [ "$2" = 1 ]; then fell="$fell ${ns}Ns@${deg}"; fi
  done
done
echo "$model: recovered $recovered of 48; fell:${fell:- none}"
