#!/usr/bin/env bash
# Bytes and position error of meshopt outputs, EXT (vertex codec 0) against KHR_meshopt_compression
# (vertex codec 1): morphkit --meshopt-extension ext|khr, Debian's gltfpack 0.18 (-cc, EXT only)
# and npm gltfpack 1.3.0 (-cc = EXT, -cz = KHR v1), the gltfpacks fed morphkit's dense float
# output of the same rig. Not a test: prints a table (docs/compression.md, issue 26).
# Errors: tools/bench/position_error.mjs against morphkit's float build (metres; vertices matched by
# position): the largest 3D error of morphed positions (base + each target at weight 1, all
# targets), also relative to the bounding-box diagonal of the base mesh.
#   tools/bench/meshopt_v1_bench.sh [RIG_DIR] [-- EXTRA MORPHKIT BUILD OPTIONS]
#   ANIM="--frames 12 --interpolation hermite" puts those animation options into every build, the
#   float reference gltfpack is fed included (issue 26's table: 12 frames of Hermite animation);
#   WEIGHTS=normalized adds --weight-outputs normalized to morphkit's rows (compact animation).
#   (default $MORPHKIT_SHARED/data/ict-facekit, MORPHKIT_SHARED defaulting to ../shared as in the
#   e2e tests; MORPHKIT_BIN overrides the binary; KEEP=DIR keeps every file measured, e.g. for
#   tools/bench/meshopt_breakdown.mjs). Normal error: morphed normals' angle against the float
#   build's, 99.9th percentile / mean, degrees (tools/bench/normal_error.mjs).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
RIG=${MORPHKIT_SHARED:-$ROOT/../shared}/data/ict-facekit
if [ $# -gt 0 ] && [ "$1" != "--" ]; then RIG=$1; shift; fi
[ "${1:-}" = "--" ] && shift
EXTRA=("$@")
read -r -a ANIMATION <<<"${ANIM:-}"
if [ -n "${WEIGHTS:-}" ]; then EXTRA+=(--weight-outputs "$WEIGHTS"); fi
BIN=${MORPHKIT_BIN:-$ROOT/build/morphkit}
ERR=$ROOT/tools/bench/position_error.mjs
GLTFPACK13=$ROOT/node_modules/gltfpack/cli.js
# NEUTRAL=FILE names the neutral when RIG has none (samples/head/arkit: samples/head/neutral.obj).
NEUTRAL=${NEUTRAL:-$(ls "$RIG"/generic_neutral_mesh.obj "$RIG"/neutral.obj 2>/dev/null | head -1 || true)}
[ -n "$NEUTRAL" ] || { echo "meshopt_v1_bench: no generic_neutral_mesh.obj or neutral.obj in $RIG" >&2; exit 2; }
[ -f "$GLTFPACK13" ] || { echo "meshopt_v1_bench: $GLTFPACK13 is absent (npm ci)" >&2; exit 2; }
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
SCALE=${SCALE:-0.01}  # ICT units are centimetres

REF=$OUT/float.glb
"$BIN" build "$NEUTRAL" --targets-dir "$RIG" --scale "$SCALE" --sparse never "${ANIMATION[@]}" -o "$REF" >/dev/null
# The base mesh's bounding-box diagonal (metres), from the reference's POSITION min/max.
DIAG=$(node -e '
  const b=require("fs").readFileSync(process.argv[1]);const n=b.readUInt32LE(12);const j=JSON.parse(b.subarray(20,20+n));
  let lo=[1/0,1/0,1/0],hi=[-1/0,-1/0,-1/0];
  for(const m of j.meshes)for(const p of m.primitives){const a=j.accessors[p.attributes.POSITION];
    for(let k=0;k<3;k++){lo[k]=Math.min(lo[k],a.min[k]);hi[k]=Math.max(hi[k],a.max[k]);}}
  const s=(j.nodes.find(x=>x.mesh!==undefined)||{}).scale||[1,1,1];
  console.log(Math.hypot(...[0,1,2].map(k=>(hi[k]-lo[k])*s[k])));' "$REF")

row() { printf '%-58s %10s %11s %10s %16s %10s\n' "$@"; }
# Animation bytes as `morphkit inspect` counts them (a compressed view: its compressed bytes).
anim_bytes() { "$BIN" inspect "$1" 2>/dev/null | sed -n 's/.*animation \([0-9]*\).*/\1/p' | tail -1; }
NERR=$ROOT/tools/bench/normal_error.mjs
measure() {  # label file
  local r n
  [ -n "${KEEP:-}" ] && mkdir -p "$KEEP" && cp "$2" "$KEEP/"
  r=$(node "$ERR" "$REF" "$2" --json 2>/dev/null || true)
  # Morphed normals: 99.9th percentile and mean angle error, degrees (tools/bench/normal_error.mjs).
  n=$(node "$NERR" "$REF" "$2" --json 2>/dev/null | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>{
    try{const r=JSON.parse(s).morphed;console.log(r.p999.toFixed(2)+"/"+r.mean.toFixed(3))}catch(e){console.log("n/a")}})')
  if [ -z "$r" ]; then row "$1" "$(stat -c %s "$2")" n/a n/a "$n" "$(anim_bytes "$2")"; return; fi
  read -r abs rel < <(echo "$r" | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>{const r=JSON.parse(s);
    if(r.unmatched){console.log("unmatched -");return;}const e=Math.max(r.base.max,r.morphed.max);
    console.log(e.toExponential(3)+" "+(e/Number(process.argv[1])).toExponential(2))})' "$DIAG")
  row "$1" "$(stat -c %s "$2")" "$abs" "$rel" "$n" "$(anim_bytes "$2")"
}
echo "rig: $RIG (diagonal $DIAG m)"
row file bytes "max err m" "err/diag" "normal 99.9%/mean" "anim bytes"
ours() {  # label, options...
  local label=$1; shift
  local f
  f="$OUT/ours-$(echo "$label" | tr -c 'a-z0-9' '-').glb"
  "$BIN" build "$NEUTRAL" --targets-dir "$RIG" --scale "$SCALE" --quantize --compress meshopt "$@" "${ANIMATION[@]}" "${EXTRA[@]}" \
    -o "$f" >/dev/null 2>&1
  measure "$label" "$f"
}
for e in ext khr; do
  ours "morphkit --meshopt-extension $e" --meshopt-extension "$e" --drop-unused-texcoords --merge-materials
done
for E in 2.5e-5 3.54e-5; do  # metres (issue 26's 2.5e-3 / 3.54e-3 at cm scale x 0.01)
  for e in ext khr; do
    ours "morphkit $e --position-error $E" --meshopt-extension "$e" --drop-unused-texcoords --merge-materials \
      --position-error "$E"
  done
done
# Bounded rounding at gltfpack 1.3.0 -cz's own largest error (3D, base or morphed; less 1% for the
# decoders' float rounding), with and without normalDeltaError (docs/compression.md).
node "$GLTFPACK13" -cz -i "$REF" -o "$OUT/gp13-cz.glb" >/dev/null
GPERR=$(node "$ERR" "$REF" "$OUT/gp13-cz.glb" --json | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>{
  const r=JSON.parse(s);console.log((0.99*Math.max(r.base.max,r.morphed.max)).toExponential(3))})')
ours "morphkit khr bounded --position-error $GPERR" --meshopt-extension khr --drop-unused-texcoords --merge-materials \
  --morph-rounding bounded --position-error "$GPERR"
for A in 0.5 1 1.25; do
  ours "morphkit khr bounded, --normal-delta-error $A" --meshopt-extension khr --drop-unused-texcoords \
    --merge-materials --morph-rounding bounded --position-error "$GPERR" --normal-delta-error "$A"
done
if command -v gltfpack >/dev/null; then
  gltfpack -cc -i "$REF" -o "$OUT/gp018-cc.glb" >/dev/null
  measure "gltfpack 0.18 -cc (EXT)" "$OUT/gp018-cc.glb"
fi
node "$GLTFPACK13" -cc -i "$REF" -o "$OUT/gp13-cc.glb" >/dev/null
measure "gltfpack 1.3.0 -cc (EXT)" "$OUT/gp13-cc.glb"
measure "gltfpack 1.3.0 -cz (KHR, v1)" "$OUT/gp13-cz.glb"
