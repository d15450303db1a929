#!/usr/bin/env bash
# cli.render.quality_final: `--quality final` anti-aliases. The same frame is rendered at
# 320x180 in final and in draft quality, and in draft at 1280x720, which box-filtered
# down to 320x180 is a 16-samples-a-pixel reference. The final frame (4x MSAA, filtered
# shadow edges) must be clearly closer to that reference than the draft frame (one sample
# a pixel): RMSE at most 0.85 of the draft's (measured: about 0.72).
# Usage: render_quality_final.sh MEIHUA WORK_DIR
set -euo pipefail
exe=$1 work=$2
command -v compare >/dev/null 2>&1 || { echo "FAIL: ImageMagick's compare is not installed (./run deps)"; exit 1; }
rm -rf "$work" && mkdir -p "$work"
cam=30,10,2.2,-0.58,2.2,2.6
"$exe" render --out "$work/final" --quality final --frames 450:450 --size 320x180 --camera "$cam"
"$exe" render --out "$work/draft" --quality draft --frames 450:450 --size 320x180 --camera "$cam"
"$exe" render --out "$work/big" --quality draft --frames 450:450 --size 1280x720 --camera "$cam"
convert "$work/big/frame_00450.png" -filter box -resize 320x180 "$work/reference.png"
rmse() { { compare -metric RMSE "$1" "$work/reference.png" null: 2>&1 || true; } | sed -n 's/.*(\([0-9.e-]*\)).*/\1/p'; }
final=$(rmse "$work/final/frame_00450.png")
draft=$(rmse "$work/draft/frame_00450.png")
echo "RMSE against the supersampled reference: final $final, draft $draft"
[ -n "$final" ] && [ -n "$draft" ] || { echo "FAIL: compare printed no RMSE"; exit 1; }
awk -v f="$final" -v d="$draft" 'BEGIN { exit !(f <= 0.85 * d) }' ||
  { echo "FAIL: the final frame is not anti-aliased (RMSE $final, draft $draft)"; exit 1; }
