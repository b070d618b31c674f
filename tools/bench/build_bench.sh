#!/usr/bin/env bash
# Benchmark (not a test): build time and peak memory of `morphkit build` on large rigs made from the
# ICT face: 10 real expressions, then 52 synthetic ones (quads), then 52 triangle-only ones.
#   tools/bench/build_bench.sh [ICT_DIR]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
ict=${1:-$root/../shared/data/ict-facekit}
bin=$root/build/morphkit
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ -x "$bin" ] || "$root/tools/build.sh" >/dev/null

node "$root/tools/bench/make_rig.mjs" "$work/quads" --count 52 --ict "$ict" >/dev/null
node "$root/tools/bench/make_rig.mjs" "$work/tris" --count 52 --triangles --ict "$ict" >/dev/null

run() {  # label, then the build arguments; best of 3 runs
  local label=$1; shift
  local best=999999 peak=0
  for _ in 1 2 3; do
    local start end ms
    start=$(date +%s%N)
    if command -v /usr/bin/time >/dev/null 2>&1; then
      /usr/bin/time -f '%M' -o "$work/mem" "$bin" build "$@" >/dev/null 2>"$work/err"
      peak=$(cat "$work/mem")
    else
      "$bin" build "$@" >/dev/null 2>"$work/err"
    fi
    end=$(date +%s%N)
    ms=$(( (end - start) / 1000000 ))
    (( ms < best )) && best=$ms
  done
  printf '%-48s %6d ms  %8s KiB peak  %10d bytes out  %d warnings\n' "$label" "$best" "${peak:-?}" \
    "$(stat -c %s "$work/out.glb")" "$(grep -c warning "$work/err" || true)"
}

echo "morphkit $("$bin" --version | cut -d' ' -f2), $(nproc) cores"
run "ICT: neutral + 10 expressions" "$ict/generic_neutral_mesh.obj" --targets-dir "$ict" --scale 0.01 -o "$work/out.glb"
run "synthetic: 26,719 positions, 52 targets, quads" "$work/quads/neutral.obj" --targets-dir "$work/quads" --scale 0.01 -o "$work/out.glb"
run "synthetic: 52 targets, triangle-only" "$work/tris/neutral.obj" --targets-dir "$work/tris" --scale 0.01 -o "$work/out.glb"
