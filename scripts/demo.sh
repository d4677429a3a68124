#!/usr/bin/env bash
# The main job on the bundled default input: simulate a phone walk with ground
# truth, label it, export it in every format, and report how the labels compare.
# Usage: scripts/demo.sh path/to/egonav OUTPUT_DIR
set -euo pipefail
egonav="$1"
out="$2"
mkdir -p "$out"

echo "== 1/4 simulate a 20 s hand-held phone walk (1080p60) with ground truth"
"$egonav" sim walk -o "$out/walk" --duration 20 --fps 60 --size 1920x1080 --seed 1 --style handheld --overwrite

echo "== 2/4 visual odometry and action labels"
"$egonav" process "$out/walk/video.mp4" -o "$out/session" --overwrite \
  --instruction "Move to find a red apple in the room."

echo "== 3/4 export the episode (Mobile-ALOHA HDF5, open folder format, TUM trajectory)"
"$egonav" export "$out/session" -o "$out/episodes" --format hdf5,folder,tum --overwrite

echo "== 4/4 compare the labels with the simulator's ground truth"
"$egonav" eval labels "$out/session" --ground-truth "$out/walk" > "$out/report.txt" 2>&1  # warnings too
cat "$out/report.txt"
echo
echo "demo outputs in $out/: walk/ (video + ground truth), session/ (session.json, diagnostics.csv,"
echo "trajectory.tum, session.vo_features.bin), episodes/ (episode_0.hdf5, folder export, trajectory), report.txt"
