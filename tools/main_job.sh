#!/usr/bin/env bash
# The README's main job: the paper's experiment 1 (paper_n1) through the node graph in
# lockstep, recorded to an MCAP bag, then the report (figures + metrics) from the bag.
# Outputs: runs/paper_n1/bag/ (rosbag2 folder), runs/paper_n1/report/, summary.json,
# trajectory.csv. Extra arguments go to bringup (e.g. --seed 3, --clock realtime).
set -euo pipefail
cd "$(dirname "$0")/.."
set +u; source tools/env.bash; set -u
out="runs/${ROBCUTT_SCENARIO:-paper_n1}"
rm -rf "$out"
mkdir -p "$out"
robcutt_run robcutt_bringup bringup --scenario "${ROBCUTT_SCENARIO:-paper_n1}" \
    --record "$out/bag" --trajectory "$out/trajectory.csv" --json "$@" > "$out/summary.json"
robcutt_run robcutt_bringup report "$out/bag" --out "$out/report"
echo "main job: summary $out/summary.json, bag $out/bag, report $out/report"
