#!/usr/bin/env bash
# Regenerates the README's pictures in docs/images/:
#   studio_live.png               the studio while training runs (headless, EGL/OSMesa)
#   studio_scrubber_u{0,050,1}.png  the exposure scrubber of one view at u = 0, 0.5, 1
#   studio_scrubber.png           the three stacked
#   synth_{room,object,forward}.jpg  one view at blur levels 1..11 next to its sharp GT
#   demo_compare.png, demo_studio.png  RUN/compare.png and RUN/studio.png of `prism3d demo`
# Needs a PRISM3D_GUI=ON build (PRISM3D=path/to/prism3d, default build/app/prism3d), xvfb-run
# (scene synthesis uses VTK) and ImageMagick's convert. Work files go to $WORK (out/docs_images).
# The pictures are deterministic up to the live one, which is taken at the first frame whose
# snapshot is at iteration >= 1500 while the trainer keeps running (its loss curve and splats are
# those of that moment; the layout and content are the same each time).
set -euo pipefail
cd "$(dirname "$0")/../.."
PRISM3D=${PRISM3D:-build/app/prism3d}
WORK=${WORK:-out/docs_images}
IMG=docs/images
XVFB=(xvfb-run -a -s "-screen 0 1280x800x24")
mkdir -p "$WORK" "$IMG"

# 1. A small motion-blurred room (12 views, 240x180, blur level 9, a milder shake than the demo's).
SCENE=$WORK/scene/room_L9
if [ ! -d "$SCENE/images" ]; then
  "${XVFB[@]}" "$PRISM3D" synth --out "$WORK/scene" --preset room --views 12 --subframes 9 --levels 9 \
    --test-views 3 --size 240x180 --points 3000 --seed 1 --quiet
fi

# 2. The studio during live training (oracle init so training starts from the GT poses/points).
"$PRISM3D" screenshot "$SCENE" --panel studio --size 1600x1000 --live-train 1500 --u 0.5 \
  --init gt-oracle --iters 3000 --downsample 1 --cap-max 30000 --out "$IMG/studio_live.png"

# 3. A finished run, then its scrubber at u = 0, 0.5, 1 (input, re-blurred, sharp at u, GT, error).
RUN=$WORK/run
if [ ! -f "$RUN/point_cloud.ply" ]; then
  "$PRISM3D" train "$SCENE" --out "$RUN" --init gt-oracle --iters 3000 --downsample 1 --cap-max 30000 \
    --checkpoint-every 1000 --nvs-pose-steps 50
fi
for u in 0 0.5 1; do
  tag=$(echo "$u" | sed 's/0\.5/050/')
  "$PRISM3D" screenshot "$RUN" --panel exposure --size 1100x290 --image 3 --u "$u" \
    --out "$IMG/studio_scrubber_u$tag.png"
done
convert "$IMG/studio_scrubber_u0.png" "$IMG/studio_scrubber_u050.png" "$IMG/studio_scrubber_u1.png" -append \
  "$IMG/studio_scrubber.png"

# 4. Blur-level strips (issue 4): view 1 of each preset at levels 1, 3, 5, 7, 9, 11.
STRIP=$WORK/strip
if [ ! -d "$STRIP/room_L11" ]; then
  "${XVFB[@]}" "$PRISM3D" synth --out "$STRIP" --preset all --views 3 --size 240x180 --test-views 1 --seed 3 --quiet
fi
label() { convert "$1" -font DejaVu-Sans -gravity NorthWest -fill white -undercolor '#000000a0' -pointsize 15 -annotate +3+3 " $2 " "$3"; }
for p in room object forward; do
  tiles=("$WORK/tile_${p}_gt.png")
  label "$STRIP/${p}_L1/gt/sharp/view_001.png" "sharp (GT)" "${tiles[0]}"
  for l in 1 3 5 7 9 11; do
    label "$STRIP/${p}_L$l/images/view_001.png" "level $l" "$WORK/tile_${p}_$l.png"
    tiles+=("$WORK/tile_${p}_$l.png")
  done
  convert "${tiles[@]}" -background '#202020' -splice 2x0 +append -chop 2x0 -quality 85 "$IMG/synth_$p.jpg"
done
# 5. The demo's pictures (its default scene, builtin initialisation, default training).
if [ ! -f "$WORK/demo/run/compare.png" ]; then
  "${XVFB[@]}" "$PRISM3D" demo --out "$WORK/demo" --headless
fi
cp "$WORK/demo/run/compare.png" "$IMG/demo_compare.png"
cp "$WORK/demo/run/studio.png" "$IMG/demo_studio.png"
echo "wrote $IMG/studio_live.png $IMG/studio_scrubber*.png $IMG/synth_*.jpg $IMG/demo_*.png"
