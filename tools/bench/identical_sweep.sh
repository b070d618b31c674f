#!/usr/bin/env bash
# Byte-identity sweep (not a test): builds the sample head and the ICT rig in every output mode and
# either saves the outputs (first run) or compares them with cmp against a saved set.
#   tools/bench/identical_sweep.sh REF_DIR            # REF_DIR empty or missing: save; else compare
#   MORPHKIT=path/to/morphkit tools/bench/identical_sweep.sh REF_DIR
#   EXTRA="--threads 1" tools/bench/identical_sweep.sh REF_DIR   # extra build options for every build
# Exit status 1 when any file differs.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
ref=${1:?usage: identical_sweep.sh REF_DIR}
bin=${MORPHKIT:-$root/build/morphkit}
ict=${ICT:-$root/../shared/data/ict-facekit}
head=$root/samples/head
extra=${EXTRA:-}
mode=compare
if [ ! -d "$ref" ] || [ -z "$(ls -A "$ref" 2>/dev/null)" ]; then mode=save; mkdir -p "$ref"; fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0

# name, then build arguments (the output path is appended)
one() {
  local name=$1; shift
  for ext in glb gltf; do
    local out=$work/$name.$ext
    # shellcheck disable=SC2086
    if ! "$bin" build "$@" $extra -o "$out" >"$work/log" 2>&1; then
      echo "FAIL build $name.$ext:"; cat "$work/log"; fail=1; continue
    fi
    local files=("$name.$ext")
    [ "$ext" = gltf ] && files+=("$name.bin")
    for f in "${files[@]}"; do
      if [ $mode = save ]; then cp "$work/$f" "$ref/$f"
      elif cmp -s "$work/$f" "$ref/$f"; then echo "same    $f"
      else echo "DIFFERS $f"; fail=1
      fi
    done
  done
}

H=("$head/neutral.obj" --targets-dir "$head")
one head-float "${H[@]}"
one head-quantize "${H[@]}" --quantize
one head-quantize-meshopt "${H[@]}" --quantize --compress meshopt
one head-draco "${H[@]}" --compress draco
one head-sparse-always "${H[@]}" --sparse always
one head-sparse-never-quantize "${H[@]}" --sparse never --quantize
one head-merge-drop "${H[@]}" --merge-materials --drop-unused-texcoords
one head-timeline "${H[@]}" --timeline "$root/samples/timelines/tour-hermite.json" --bake 30
one head-timeline-quantize "${H[@]}" --timeline "$root/samples/timelines/tour-hermite.json" --quantize
I=("$ict/generic_neutral_mesh.obj" --targets-dir "$ict" --scale 0.01)
one ict-float "${I[@]}"
one ict-quantize-meshopt "${I[@]}" --quantize --compress meshopt
one ict-quantize "${I[@]}" --quantize --morph-rounding position

# The sample rig file and a capture build (a generated Live Link Face-style take on an ARKit rig).
one head-rig --rig "$root/samples/rigs/head.rig.json"
node "$root/tools/bench/make_take.mjs" "$work/take" --seconds 4 >/dev/null
T=("$work/take/rig/neutral.obj" --targets-dir "$work/take/rig" --capture "$work/take/take.csv")
one capture-hermite "${T[@]}"
one capture-linear-quantize "${T[@]}" --fit linear --quantize

if [ $mode = save ]; then echo "saved $(ls "$ref" | wc -l) files in $ref"; exit 0; fi
[ $fail = 0 ] && echo "all identical" || echo "SOME DIFFER"
exit $fail
