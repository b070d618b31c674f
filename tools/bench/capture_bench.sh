#!/usr/bin/env bash
# Face-capture fitting (docs/capture.md): a synthetic 2-minute, 60 fps, 52-channel Live Link Face
# take (tools/bench/make_take.mjs) on a 52-target grid rig, built with --fit hermite / linear / none,
# and gltfpack's output of the --fit none file beside them. Not a test: prints a table.
# Per file: build seconds (best of 3, the whole command), the fit's own seconds (its report), keys,
# animation bytes (`morphkit inspect`), and the largest error against the take at every row and
# channel, measured by `morphkit sample` (tools/bench/take_error.mjs), not by the fit's own report;
# and the largest overshoot between rows: at 4 points between each pair of rows (sampled at 5x the
# take's rate), how far the played weight leaves the two rows' range.
#   tools/bench/capture_bench.sh [SECONDS] [FPS] [NOISE]   (defaults 120 60 0.0002; MORPHKIT_BIN overrides)
#   CLAMP=1 makes the take with make_take.mjs --clamp: every value within [0, 1], as ARKit writes them.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BIN=${MORPHKIT_BIN:-$ROOT/build/morphkit}
SECONDS_=${1:-120}; FPS=${2:-60}; NOISE=${3:-0.0002}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
CLAMPED=()
if [ -n "${CLAMP:-}" ]; then CLAMPED=(--clamp); fi
node "$ROOT/tools/bench/make_take.mjs" "$OUT" --seconds "$SECONDS_" --fps "$FPS" --noise "$NOISE" "${CLAMPED[@]}"
TAKE=$OUT/take.csv
now() { date +%s.%N; }
best_of_3() {  # seconds of the fastest of three runs of "$@"
  local best=1e9 t0 t1
  for _ in 1 2 3; do
    t0=$(now); "$@" >/dev/null 2>&1; t1=$(now)
    best=$(echo "$t1 $t0 $best" | awk '{d=$1-$2; print (d<$3)?d:$3}')
  done
  printf '%.3f' "$best"
}
anim_bytes() { "$BIN" inspect "$1" | sed -n 's/.*animation \([0-9]*\).*/\1/p' | tail -1; }
keys_of() { "$BIN" inspect "$1" | sed -n "s/^animation 0 .*s, \([0-9]*\) keys, \([A-Z]*\).*/\1 \2/p"; }
error_of() { node "$ROOT/tools/bench/take_error.mjs" "$TAKE" "$1" --fps "$FPS" |
  node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>{const r=JSON.parse(s);console.log(`${r.maxError.toExponential(2)} (${r.channel} at ${r.at.toFixed(2)} s)|${r.maxOvershoot.toExponential(2)}${r.maxOvershoot>0?` (${r.overshootChannel} at ${r.overshootAt.toFixed(3)} s)`:""}`)})'; }
row() { printf '%-42s %8s %8s %17s %11s  %-36s %s\n' "$@"; }
fit_seconds() { "$@" 2>/dev/null | sed -n 's/.*fitted in \([0-9.]*\) s/\1/p'; }
echo "take: $(($(wc -l <"$TAKE") - 1)) rows x 52 channels at $FPS fps, noise +-$NOISE; $(du -h "$TAKE" | cut -f1) of CSV"
row file build-s fit-s keys anim-bytes max-error-vs-take max-overshoot-between-rows
# Each fit four ways (docs/compression.md, "Compact animation"): float outputs, --weight-outputs
# normalized, and each with --compress meshopt --meshopt-extension khr (the animation views compressed).
for fit in hermite linear none; do
  for store in float normalized float-khr khr; do
    f=$OUT/$fit-$store.glb
    extra=()
    if [ "$store" = normalized ] || [ "$store" = khr ]; then extra+=(--weight-outputs normalized); fi
    if [ "$store" != float ] && [ "$store" != normalized ]; then extra+=(--compress meshopt --meshopt-extension khr); fi
    cmd=("$BIN" build "$OUT/rig/neutral.obj" --targets-dir "$OUT/rig" --capture "$TAKE" --fit "$fit" "${extra[@]}" -o "$f")
    s=$(best_of_3 "${cmd[@]}")
    fs=$(fit_seconds "${cmd[@]}")
    IFS='|' read -r err over <<<"$(error_of "$f")"
    label="morphkit --fit $fit"
    if [ "$store" = normalized ]; then label="$label, normalized"; fi
    if [ "$store" = float-khr ]; then label="$label, khr"; fi
    if [ "$store" = khr ]; then label="$label, normalized+khr"; fi
    row "$label" "$s" "$fs" "$(keys_of "$f")" "$(anim_bytes "$f")" "$err" "$over"
  done
  if [ "$fit" = none ]; then cp "$OUT/none-float.glb" "$OUT/none.glb"; fi
done
if command -v gltfpack >/dev/null; then
  g=$OUT/gltfpack.glb
  s=$(best_of_3 gltfpack -i "$OUT/none.glb" -o "$g")
  gltfpack -i "$OUT/none.glb" -o "$g" >/dev/null 2>&1
  IFS='|' read -r err over <<<"$(error_of "$g")"
  row "gltfpack (of --fit none)" "$s" "-" "$(keys_of "$g")" "$(anim_bytes "$g")" "$err" "$over"
else
  echo "gltfpack not installed: its row skipped"
fi
"$BIN" build "$OUT/rig/neutral.obj" --targets-dir "$OUT/rig" --capture "$TAKE" -o "$OUT/report.glb" 2>/dev/null | grep 'capture '
