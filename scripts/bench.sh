#!/usr/bin/env bash
# Runs every benchmark and prints its figures (README "Benchmarks").
# Usage: scripts/bench.sh [build_dir] [work_dir]
#   env: QUICK=1 skips the 10-minute memory run and the label-quality sweep.
set -euo pipefail
build="${1:-build}"
work="${2:-/tmp/egonav-bench}"
egonav="$build/app/egonav"
mkdir -p "$work"

walk="$work/walk1080p60"
if [ ! -f "$walk/video.mp4" ]; then
  echo "== generating a 20 s 1080p60 hand-held walk"
  "$egonav" sim walk -o "$walk" --duration 20 --fps 60 --size 1920x1080 --seed 11 --style handheld -q --overwrite
fi

echo "== VO throughput, 1080p60 input, 2 cores (real-time factor = processing fps / video fps)"
"$build/bench/egonav_bench_vo" "$walk/video.mp4" --features orb
"$build/bench/egonav_bench_vo" "$walk/video.mp4" --features sift

echo "== end-to-end 'egonav process' on the same video (default options)"
/usr/bin/time -f "wall %e s, peak RSS %M KiB" "$egonav" process "$walk/video.mp4" -o "$work/session1080" -q --overwrite

if [ -z "${QUICK:-}" ]; then
  long="$work/walk10min.mp4"
  if [ ! -f "$long" ]; then
    echo "== making a 10-minute 1080p60 video (the 20 s walk looped 30 times, stream copy)"
    ffmpeg -loglevel error -y -stream_loop 29 -i "$walk/video.mp4" -c copy "$long"
  fi
  echo "== peak resident memory of 'egonav process' on 20 s vs 10 min (must be flat in length)"
  /usr/bin/time -f "10 min: wall %e s, peak RSS %M KiB" "$egonav" process "$long" -o "$work/session10min" -q \
    --overwrite --allow-no-motion
fi

echo "== HDF5 export of that session (600 samples at 30 Hz) by gzip level: wall time and file size"
for level in 0 1 4 6; do
  /usr/bin/time -f "gzip $level: wall %e s" "$egonav" export "$work/session1080" -o "$work/export-gzip$level" \
    --format hdf5 --hdf5-gzip "$level" --instruction "Move to find a red apple in the room." -q --overwrite
  du -s --block-size=1000000 "$work/export-gzip$level/hdf5" | awk '{print "  " $1 " MB (10^6 bytes)"}'
done

echo "== relative pose on the TUM pairs (if ../shared/data is present)"
if [ -d ../shared/data/tum_fr3_office ]; then
  "$egonav" eval relpose ../shared/data/tum_fr3_office/pairs_with_gt.txt --images-root ../shared/data/tum_fr3_office -q
  "$egonav" eval relpose ../shared/data/tum_fr3_office/pairs_with_gt.txt --images-root ../shared/data/tum_fr3_office -q \
    --ransac ransac --ransac-threshold 1 --features sift
fi

for extra in egonav_bench_sim egonav_bench_video egonav_bench_learned egonav_bench_gui; do
  if [ -x "$build/bench/$extra" ]; then
    echo "== $extra"
    "$build/bench/$extra" || echo "($extra needs arguments or data; see --help)"
  fi
done

if [ -z "${QUICK:-}" ]; then
  echo "== label quality on synthetic walks (default vs paper preset)"
  bash bench/label_quality.sh "$egonav" "$work/labels" 1 2 3 4
fi
