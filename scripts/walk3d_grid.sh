#!/bin/bash
# The 3D walk over a grid from standing: speeds 0.5-1.3 m/s by 0.1, turning 0, 5, 10 and
# 15 deg/s, 30 steps each; prints how many walked all 30 and the steps walked in all.
# Environment knobs are passed to examples/walk3d.rs (see its docs).
# usage: scripts/walk3d_grid.sh [LABEL]
set -e
cd "$(dirname "$0")/.."
cargo build --release --example walk3d -q
bin=target/release/examples/walk3d
walked=0; total=0; steps=0
for v in 0.5 0.6 0.7 0.8 0.9 1.0 1.1 1.2 1.3; do
  for t in 0 5 10 15; do
    s=$($bin "$v" 30 "$t" | python3 -c 'import json,sys; t=sys.stdin.read(); print(json.loads(t[t.index("{"):])["steps_completed"])')
    total=$((total + 1)); steps=$((steps + s))
    if [ "$s" = 30 ]; then walked=$((walked + 1)); fi
  done
done
echo "${1:-grid}: walked $walked of $total, $steps steps"
