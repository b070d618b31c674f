#!/usr/bin/env bash
# Per-target clips (docs/pointer.md): the ICT rig (neutral + its 10 expressions, ../shared/data/
# ict-facekit) playing a captured take (tools/bench/make_take.mjs: a Live Link Face CSV whose
# channels the automatic mapping sends to the rig's targets by name), built with
# --animation-channels weights and pointer at the same --fit and --fit-tolerance. Not a test: prints
# a table. Per file: keys (weights: shared keys x targets; pointer: the sum over the channels),
# animation bytes (`morphkit inspect`: the samplers' bufferViews), the JSON chunk's bytes (the
# pointer file's extra channels and accessors live there), and the largest error against the take
# at every row, measured by `morphkit sample` (tools/bench/take_error.mjs), not by the fit's report.
# With REST=1 the take is rewritten first so that only the blinks and the jaw move: every other
# channel holds its first row's value (a performer who talks and blinks with a still brow and
# cheeks), the case per-target keys are for; the table says which take it measured.
#   [REST=1] tools/bench/pointer_bench.sh [SECONDS] [FPS] [NOISE] [TOLERANCE]   (defaults 120 60 0.0002 0.001)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BIN=${MORPHKIT_BIN:-$ROOT/build/morphkit}
ICT=${ICT:-$ROOT/../shared/data/ict-facekit}
SECONDS_=${1:-120}; FPS=${2:-60}; NOISE=${3:-0.0002}; TOL=${4:-0.001}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
node "$ROOT/tools/bench/make_take.mjs" "$OUT" --seconds "$SECONDS_" --fps "$FPS" --noise "$NOISE" >/dev/null
TAKE=$OUT/take.csv
if [ "${REST:-0}" = 1 ]; then  # hold every channel but EyeBlinkLeft/Right and JawOpen at its first row
  awk -F, -v OFS=, 'NR == 1 { for (i = 1; i <= NF; i++) keep[i] = (i <= 2 || $i ~ /^(EyeBlinkLeft|EyeBlinkRight|JawOpen)$/); print; next }
    NR == 2 { for (i = 1; i <= NF; i++) first[i] = $i }
    { for (i = 1; i <= NF; i++) if (!keep[i]) $i = first[i]; print }' "$TAKE" > "$OUT/rest.csv"
  mv "$OUT/rest.csv" "$TAKE"
fi
anim_bytes() { "$BIN" inspect "$1" | sed -n 's/.*animation \([0-9]*\).*/\1/p' | tail -1; }
json_bytes() { node -e 'const b=require("fs").readFileSync(process.argv[1]);console.log(b.readUInt32LE(12))' "$1"; }
keys_of() { "$BIN" inspect --json "$1" | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>{
  const r=JSON.parse(s), a=r.animations[0], t=r.meshes[0].targets.length;
  console.log(a.pointerChannels ? `${a.pointerChannels} channels` : `${a.keys} x ${t} targets`)})'; }
key_total() { "$BIN" build "$ICT/generic_neutral_mesh.obj" --targets-dir "$ICT" --scale 0.01 --capture "$TAKE" \
  --fit "$1" --fit-tolerance "$TOL" --animation-channels "$2" -o "$OUT/tmp.glb" 2>&1 | sed -n 's/.*-> \([0-9]*\) keys.*/\1/p'; }
error_of() { node "$ROOT/tools/bench/take_error.mjs" "$TAKE" "$1" --fps "$FPS" |
  node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>{const r=JSON.parse(s);console.log(`${r.maxError.toExponential(2)} (${r.channel})`)})'; }
row() { printf '%-30s %-22s %10s %10s %10s  %s\n' "$@"; }
echo "ICT rig ($(ls "$ICT"/*.obj | wc -l) OBJ files) with a $SECONDS_ s take at $FPS fps, noise +-$NOISE, --fit-tolerance $TOL$([ "${REST:-0}" = 1 ] && echo ', only the blinks and the jaw moving (REST=1)')"
row file keys key-total anim-bytes json-bytes max-error-vs-take
for fit in hermite linear; do
  declare -A bytes=()
  for ch in weights pointer; do
    f=$OUT/$fit-$ch.glb
    "$BIN" build "$ICT/generic_neutral_mesh.obj" --targets-dir "$ICT" --scale 0.01 --capture "$TAKE" \
      --fit "$fit" --fit-tolerance "$TOL" --animation-channels "$ch" -o "$f" >/dev/null 2>&1
    bytes[$ch]=$(anim_bytes "$f")
    row "--fit $fit --animation-channels $ch" "$(keys_of "$f")" "$(key_total "$fit" "$ch")" "${bytes[$ch]}" \
      "$(json_bytes "$f")" "$(error_of "$f")"
  done
  awk -v w="${bytes[weights]}" -v p="${bytes[pointer]}" -v f="$fit" \
    'BEGIN { printf "  --fit %s: pointer stores %.2fx less animation than weights\n", f, w / p }'
done
