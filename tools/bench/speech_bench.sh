#!/usr/bin/env bash
# Speech fitting (docs/speech.md): a synthetic Azure TTS blend-shape stream (tools/bench/make_azure.mjs;
# default 10 minutes: 36,000 frames x 55 values) built onto the capture benchmark's 52-target grid
# rig (tools/bench/make_take.mjs), whose ARKit-named targets the blend shapes drive one to one.
# Not a test: prints the input size, the build's own fit report (rows -> keys, max error, fit
# seconds; the goal is under 1 s for 10 minutes), the whole build's seconds (best of 3) and the
# fitted clip's animation bytes (`morphkit inspect`).
#   tools/bench/speech_bench.sh [SECONDS] [TOLERANCE]   (defaults 600 0.001; MORPHKIT_BIN overrides)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BIN=${MORPHKIT_BIN:-$ROOT/build/morphkit}
SECONDS_=${1:-600}; TOL=${2:-0.001}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
node "$ROOT/tools/bench/make_take.mjs" "$OUT" --seconds 1 >/dev/null  # the rig only
node "$ROOT/tools/bench/make_azure.mjs" "$OUT/stream.json" --seconds "$SECONDS_"
echo "input: $(du -h "$OUT/stream.json" | cut -f1) of Azure viseme events"
cmd=("$BIN" build "$OUT/rig/neutral.obj" --targets-dir "$OUT/rig" --speech "$OUT/stream.json" --fit-tolerance "$TOL" -o "$OUT/speech.glb")
"${cmd[@]}" 2>/dev/null | grep 'speech '
best=1e9
for _ in 1 2 3; do
  t0=$(date +%s.%N); "${cmd[@]}" >/dev/null 2>&1; t1=$(date +%s.%N)
  best=$(echo "$t1 $t0 $best" | awk '{d=$1-$2; print (d<$3)?d:$3}')
done
printf 'build (whole command, best of 3): %.3f s\n' "$best"
"$BIN" inspect "$OUT/speech.glb" | grep -E 'animation' | head -3
echo "file: $(stat -c %s "$OUT/speech.glb") bytes"
