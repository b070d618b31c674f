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
# Opt-in: no TEXCOORD_0 where no material has a texture, UV-seam vertices welded (what gltfpack does
# by default), so this row compares with gltfpack on equal terms.
f="$OUT/auto-q-meshopt-dropuv.glb"
t0=$(now)
"$BIN" build "$NEUTRAL" --targets-dir "$RIG" --scale 0.01 --quantize --compress meshopt --drop-unused-texcoords \
  "${EXTRA[@]}" -o "$f" >/dev/null 2>&1
t1=$(now)
read -r eb em < <(errors "$REF" "$f")
row "sparse-auto quantize meshopt drop-uv" "$(stat -c %s "$f")" "$(printf '%.2f' "$(echo "$t1 - $t0" | bc)")" "$eb" "$em"
if command -v gltfpack >/dev/null; then
  for src in never-none auto-none; do
    t0=$(now)
    gltfpack -cc -i "$OUT/$src.glb" -o "$OUT/gltfpack-$src.glb" >/dev/null
    t1=$(now)
    read -r eb em < <(errors "$REF" "$OUT/gltfpack-$src.glb")
    row "gltfpack -cc (ours: $src)" "$(stat -c %s "$OUT/gltfpack-$src.glb")" \
      "$(printf '%.2f' "$(echo "$t1 - $t0" | bc)")" "$eb" "$em"
  done
else
  echo "gltfpack not installed (tools/packages.txt)" >&2
fi
