#!/bin/sh
# Regenerates the README screenshots with egonav-gui itself (headless EGL, no
# display needed): docs/screenshots/studio.png (the full UI on a processed sim
# walk, hand-held like make demo's) and docs/screenshots/painting_review.png
# (corrections painted on the action strip, a selection, the review tab).
#
#   scripts/screenshots.sh            # uses ./build-gui; BUILD=... to change
set -eu
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build-gui}
WORK=${WORK:-/tmp/egonav-screenshots}
OUT=docs/screenshots
mkdir -p "$WORK" "$OUT"
if [ ! -f "$WORK/session/session.json" ]; then
  "$BUILD/app/egonav" sim walk -o "$WORK/walk" --duration 10 --fps 30 --size 960x540 --seed 2 \
    --style handheld --overwrite
  "$BUILD/app/egonav" process "$WORK/walk/video.mp4" -o "$WORK/session"
fi
# HOME: keep the user's recent-files list out of it.
export HOME="$WORK" XDG_CONFIG_HOME=
"$BUILD/app/egonav-gui" "$WORK/session/session.json" --frame 150 --width 1600 --height 1000 \
  --screenshot "$OUT/studio.png"
cat > "$WORK/painting_review.txt" <<EOS
# Edits are made in memory only (no save): the session stays as processed.
open $WORK/session/session.json
paint 40 75 stop_straight
paint 200 232 forward_right
paint 110 114 stop_left
paint 118 122 stop_right
paint 126 130 stop_left
select 180 250
brush forward_right
tool paint
frame 215
tab Review
screenshot $OUT/painting_review.png
EOS
"$BUILD/app/egonav-gui" --script "$WORK/painting_review.txt" --width 1600 --height 1000
echo "wrote $OUT/studio.png $OUT/painting_review.png"
