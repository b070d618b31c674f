#!/usr/bin/env bash
# Output bytes, build time and position error of every compact-output mode on the ICT rig, with
# gltfpack -cc applied to our own uncompressed output side by side. Not a test: prints a table
# (docs/compression.md). Errors are in metres against our float, uncompressed build, measured by
# tools/bench/position_error.mjs (independent decoder; vertices matched by position): the largest
# per-axis error of base positions and of morphed positions (base + each target at weight 1).
#   tools/bench/compress_bench.sh [RIG_DIR] [-- EXTRA BUILD OPTIONS]
#   (default ../shared/data/ict-facekit; MORPHKIT_BIN overrides the binary)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
RIG=$ROOT/../shared/data/ict-facekit
if [ $# -gt 0 ] && [ "$1" != "--" ]; then RIG=$1; shift; fi
[ "${1:-}" = "--" ] && shift
EXTRA=("$@")
BIN=${MORPHKIT_BIN:-$ROOT/build/morphkit}
ERR=$ROOT/tools/bench/position_error.mjs
NEUTRAL=$RIG/generic_neutral_mesh.obj
[ -f "$NEUTRAL" ] || { echo "compress_bench: $NEUTRAL is absent" >&2; exit 2; }
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

now() { date +%s.%N; }
# base and morphed per-axis max error of $2 against the reference $1
errors() {  # n/a when the file cannot be decoded here (Draco) or vertices do not match
  local out
  out=$(node "$ERR" "$1" "$2" --json 2>/dev/null) || true
  echo "${out:-{\"unmatched\":-1\}}" | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>{const r=JSON.parse(s);
    const f=(x)=>x===0?"0":x.toExponential(2);if(r.unmatched)return console.log("n/a n/a");console.log(`${f(r.base.maxAxis)} ${f(r.morphed.maxAxis)}`)})'
}
row() { printf '%-34s %10s %7s %10s %10s\n' "$@"; }
row mode bytes seconds base-err morph-err
REF=$OUT/never-none.glb
for sparse in never auto; do
  for q in "" --quantize; do
    for c in none meshopt draco; do
      [ "$c" = draco ] && [ -n "$q" ] && continue  # draco refuses --quantize (docs/compression.md)
      name="sparse-$sparse${q:+ quantize} $c"
      f="$OUT/$sparse${q:+-q}-$c.glb"
      t0=$(now)
      "$BIN" build "$NEUTRAL" --targets-dir "$RIG" --scale 0.01 --sparse "$sparse" $q --compress "$c" "${EXTRA[@]}" \
        -o "$f" >/dev/null
      t1=$(now)
      read -r eb em < <(errors "$REF" "$f")
      row "$name" "$(stat -c %s "$f")" "$(printf '%.2f' "$(echo "$t1 - $t0" | bc)")" "$eb" "$em"
    done
  done
done
# Opt-in: no TEXCOORD_0 where no material has a texture, UV-seam vertices welded, and equal materials
# merged (both what gltfpack does by default), so these rows compare with gltfpack on equal terms.
ours() {  # label, extra options...: one build of the compact mode, one row
  local label=$1; shift
  local f="$OUT/ours-$(echo "$label" | tr -c 'a-z0-9' '-').glb"
  local t0 t1 eb em
  t0=$(now)
  "$BIN" build "$NEUTRAL" --targets-dir "$RIG" --scale 0.01 --quantize --compress meshopt "$@" "${EXTRA[@]}" \
    -o "$f" >/dev/null 2>&1
  t1=$(now)
  read -r eb em < <(errors "$REF" "$f")
  row "$label" "$(stat -c %s "$f")" "$(printf '%.2f' "$(echo "$t1 - $t0" | bc)")" "$eb" "$em"
}
ours "auto quantize meshopt drop-uv" --drop-unused-texcoords
ours "  + merge-materials" --drop-unused-texcoords --merge-materials
if command -v gltfpack >/dev/null; then
  for src in never-none auto-none; do
    t0=$(now)
    gltfpack -cc -i "$OUT/$src.glb" -o "$OUT/gltfpack-$src.glb" >/dev/null
    t1=$(now)
    read -r eb em < <(errors "$REF" "$OUT/gltfpack-$src.glb")
    row "gltfpack -cc (ours: $src)" "$(stat -c %s "$OUT/gltfpack-$src.glb")" \
      "$(printf '%.2f' "$(echo "$t1 - $t0" | bc)")" "$eb" "$em"
  done
  # At gltfpack's error: --position-error = its morphed per-axis error, lowered in 3% steps until no
  # measure of ours (base and morphed; per axis, 3D, RMS) exceeds gltfpack's (as the e2e test does).
  GP_JSON=$(node "$ERR" "$REF" "$OUT/gltfpack-never-none.glb" --json)
  at_gltfpack_error() {  # label, options...
    local label=$1; shift
    local E f
    E=$(echo "$GP_JSON" | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>console.log(JSON.parse(s).morphed.maxAxis))')
    for _ in 1 2 3 4 5; do
      E=$(node -e "console.log(Number($E).toPrecision(3))")
      f="$OUT/at-gp-$(echo "$label" | tr -c 'a-z0-9' '-').glb"
      "$BIN" build "$NEUTRAL" --targets-dir "$RIG" --scale 0.01 --quantize --compress meshopt --position-error "$E" \
        "$@" "${EXTRA[@]}" -o "$f" >/dev/null 2>&1
      node -e 'const [g,o]=process.argv.slice(1).map(JSON.parse);const bad=["base","morphed"].some(k=>["maxAxis","max","rms"].some(m=>o[k][m]>g[k][m]));process.exit(bad?1:0)' \
        "$GP_JSON" "$(node "$ERR" "$REF" "$f" --json)" && break
      E=$(node -e "console.log($E * 0.97)")
    done
    ours "$label (E $E)" --position-error "$E" "$@"
  }
  at_gltfpack_error "at gltfpack's error, drop-uv" --drop-unused-texcoords
  at_gltfpack_error "  + merge-materials" --drop-unused-texcoords --merge-materials
  # The largest error of either file (base or morphed) equal to gltfpack's largest, position rounding:
  E=$(echo "$GP_JSON" | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>{const r=JSON.parse(s);console.log(Math.max(r.base.maxAxis,r.morphed.maxAxis).toPrecision(3))})')
  ours "max error = gltfpack's, position rounding, drop-uv, merge (E $E)" --drop-unused-texcoords --merge-materials \
    --morph-rounding position --position-error "$E"
  echo "3D and RMS errors: node tools/bench/position_error.mjs FLOAT.glb FILE.glb (see docs/compression.md)"
else
  echo "gltfpack not installed (tools/packages.txt)" >&2
fi
