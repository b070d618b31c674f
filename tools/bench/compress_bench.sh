#!/usr/bin/env bash
# Output bytes and build time of every compact-output mode on the ICT rig, with gltfpack -cc applied
# to our own uncompressed output side by side. Not a test: prints a table (docs/compression.md).
#   tools/bench/compress_bench.sh [RIG_DIR]   (default ../shared/data/ict-facekit; MORPHKIT_BIN overrides)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
RIG=${1:-$ROOT/../shared/data/ict-facekit}
BIN=${MORPHKIT_BIN:-$ROOT/build/morphkit}
NEUTRAL=$RIG/generic_neutral_mesh.obj
[ -f "$NEUTRAL" ] || { echo "compress_bench: $NEUTRAL is absent" >&2; exit 2; }
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

now() { date +%s.%N; }
printf '%-32s %12s %8s\n' mode bytes seconds
for sparse in never auto; do
  for q in "" --quantize; do
    for c in none meshopt; do
      name="sparse-$sparse${q:+ quantize} compress-$c"
      f="$OUT/$sparse${q:+-q}-$c.glb"
      t0=$(now)
      "$BIN" build "$NEUTRAL" --targets-dir "$RIG" --scale 0.01 --sparse "$sparse" $q --compress "$c" -o "$f" >/dev/null
      t1=$(now)
      printf '%-32s %12d %8.2f\n' "$name" "$(stat -c %s "$f")" "$(echo "$t1 - $t0" | bc)"
    done
  done
done
if command -v gltfpack >/dev/null; then
  for src in never-none auto-none; do
    t0=$(now)
    gltfpack -cc -i "$OUT/$src.glb" -o "$OUT/gltfpack-$src.glb" >/dev/null
    t1=$(now)
    printf '%-32s %12d %8.2f\n' "gltfpack -cc (ours: $src)" "$(stat -c %s "$OUT/gltfpack-$src.glb")" "$(echo "$t1 - $t0" | bc)"
  done
else
  echo "gltfpack not installed (tools/packages.txt)" >&2
fi
