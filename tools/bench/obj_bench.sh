#!/usr/bin/env bash
# OBJ reader benchmarks (not a test): the ICT rig build, one 100,000-corner face, and an OBJ whose
# mtllib holds a million materials. Prints the median wall time of RUNS runs and the peak RSS.
#   tools/bench/obj_bench.sh [MORPHKIT_BIN] [ICT_DIR] [RUNS]
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
bin=${1:-$here/build/morphkit}
ict=${2:-$here/../shared/data/ict-facekit}
runs=${3:-5}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# median wall seconds and max peak KiB over $runs runs of "$@"
measure() {
    local times=() peak=0
    for _ in $(seq "$runs"); do
        /usr/bin/time -f '%e %M' -o "$work/t" "$@" >/dev/null 2>&1 || { echo "failed: $*" >&2; return 1; }
        read -r s kb <"$work/t"
        times+=("$s")
        ((kb > peak)) && peak=$kb
    done
    local med
    med=$(printf '%s\n' "${times[@]}" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
    printf '%8s s  %6d MiB  %s\n' "$med" $((peak / 1024)) "$label"
}

if [ -d "$ict" ]; then
    label="ICT build (neutral + $(($(ls "$ict"/*.obj | wc -l) - 1)) targets)"
    measure "$bin" build "$ict/generic_neutral_mesh.obj" --targets-dir "$ict" --scale 0.01 -o "$work/ict.glb"
fi

# One face of 100,000 corners on a circle.
awk 'BEGIN { n = 100000; for (i = 0; i < n; i++) { a = 6.283185307179586 * i / n; printf "v %.7f %.7f 0\n", cos(a), sin(a) }
             printf "f"; for (i = 1; i <= n; i++) printf " %d", i; printf "\n" }' >"$work/ngon.obj"
label="one 100,000-corner face"
measure "$bin" build "$work/ngon.obj" -o "$work/ngon.glb"

# A million materials (about 30 MB of MTL); the mesh uses the last one.
awk 'BEGIN { for (i = 0; i < 1000000; i++) printf "newmtl m%d\nKd 0.5 0.25 %.3f\n", i, (i % 1000) / 1000 }' >"$work/many.mtl"
printf 'mtllib many.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m999999\nf 1 2 3\n' >"$work/many.obj"
label="a million materials ($(($(stat -c %s "$work/many.mtl") / 1048576)) MiB of MTL)"
measure "$bin" build "$work/many.obj" -o "$work/many.glb"
