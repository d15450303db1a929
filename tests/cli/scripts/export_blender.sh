#!/usr/bin/env bash
# cli.export_blender: the default glTF export plays in Blender (Debian's blender and its
# glTF importer) as `meihua sample` poses it: every joint within 1 mm at every sampled
# time (10 a second over the whole demo, its jumps included; the times fall on frames).
# With `--interpolation auto` Blender 3.4 puts the performer hundreds of millimetres off
# in flights (its importer does not play cubic-spline tangents as the glTF specification
# defines them), which is why the default is linear.
# Usage: export_blender.sh MEIHUA WORK_DIR. Exit 77 (skip) without blender, except under CI=true.
set -euo pipefail
exe=$1 work=$2 here=$(cd "$(dirname "$0")" && pwd)
if ! command -v blender >/dev/null 2>&1; then
  [ "${CI:-}" = true ] && { echo "FAIL: blender is not installed (./run deps), CI=true"; exit 1; }
  echo "skip: blender is not installed (./run deps)"; exit 77
fi
rm -rf "$work" && mkdir -p "$work"
"$exe" export --gltf "$work/demo.glb" >/dev/null
"$exe" sample --fps 10 --json >"$work/sample.json"
blender -b --factory-startup --python-exit-code 1 --python "$here/blender_compare.py" -- \
  "$work/demo.glb" "$work/sample.json" 1.0 >"$work/blender.log" 2>&1 || {
  grep -E 'blender:|FAIL|Error|Traceback' "$work/blender.log" | head -n 20; exit 1; }
grep -E '^blender:' "$work/blender.log"
