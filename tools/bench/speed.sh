#!/usr/bin/env bash
# Speed benchmark (not a test): wall time (median of RUNS), peak RSS (/usr/bin/time -v "Maximum
# resident set size") and output bytes of `morphkit build`, side by side with `gltfpack -noq` on the
# same single OBJ, then morphkit alone on rigs. Results and the machine go in docs/benchmarks.md.
#   tools/bench/speed.sh [--runs 5] [--huge] [--keep DIR] [-- EXTRA BUILD OPTIONS]
#   --huge: also 1M vertices x 52 targets (about 7.5 GB of OBJ in the work folder; deleted after)
#   MORPHKIT=path/to/morphkit, WORK=folder for generated rigs (default: a temporary one in /tmp)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin=${MORPHKIT:-$root/build/morphkit}
ict=${ICT:-$root/../shared/data/ict-facekit}
runs=5 huge=0 extra=()
while [ $# -gt 0 ]; do
  case $1 in
    --runs) runs=$2; shift 2 ;;
    --huge) huge=1; shift ;;
    --) shift; extra=("$@"); break ;;
    *) echo "usage: speed.sh [--runs N] [--huge] [-- BUILD OPTIONS]" >&2; exit 2 ;;
  esac
done
work=${WORK:-$(mktemp -d /tmp/morphkit-speed.XXXXXX)}
mkdir -p "$work"
trap 'rm -rf "$work"' EXIT
command -v gltfpack >/dev/null || { echo "gltfpack not installed" >&2; exit 2; }

# Runs "$@" RUNS times; prints "median_seconds peak_kib" (peak: the largest of the runs).
measure() {
  local times=() peak=0
  for _ in $(seq "$runs"); do
    /usr/bin/time -v -o "$work/time" "$@" >/dev/null 2>"$work/err" || { cat "$work/err" >&2; return 1; }
    local wall kib
    wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, p, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + p[i]; print s}' "$work/time")
    kib=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$work/time")
    times+=("$wall")
    (( kib > peak )) && peak=$kib
  done
  printf '%s %s\n' "$(printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}')" "$peak"
}

row() {  # label seconds kib bytes [note]
  printf '%-44s %8.3f s %9.1f MiB %12d bytes  %s\n' "$1" "$2" "$(echo "$3 / 1024" | bc -l)" "$4" "${5:-}"
}

mk() {  # label, output, build arguments...
  local label=$1 out=$2; shift 2
  read -r s kib < <(measure "$bin" build "$@" "${extra[@]}" -o "$out")
  row "$label" "$s" "$kib" "$(stat -c %s "$out")" "$(largest "$@")"
}

largest() {  # "input X MB, largest file Y MB" of the OBJ arguments / folders
  local total=0 big=0
  for a in "$@"; do
    if [ -d "$a" ]; then set -- "$a"/*.obj; else [ -f "$a" ] && [[ $a == *.obj ]] || continue; set -- "$a"; fi
    for f in "$@"; do
      local n; n=$(stat -c %s "$f"); total=$((total + n)); (( n > big )) && big=$n
    done
  done
  printf 'input %.1f MB, largest %.1f MB' "$(echo "$total / 1000000" | bc -l)" "$(echo "$big / 1000000" | bc -l)"
}

echo "morphkit $("$bin" --version | awk '{print $2}'), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), runs=$runs"
echo "generating rigs in $work ..."
node "$root/tools/bench/make_grid.mjs" "$work/grid" --side 448 --count 52 >/dev/null
node "$root/tools/bench/make_rig.mjs" "$work/ict57" --count 57 --ict "$ict" >/dev/null

echo "--- single OBJ: 200,704-vertex grid (v/vt/vn), no targets"
one=$work/single
mkdir -p "$one"
cp "$work/grid/neutral.obj" "$work/grid/grid.mtl" "$one/"
read -r gs gk < <(measure gltfpack -i "$one/neutral.obj" -o "$work/gltfpack.glb" -noq)
gb=$(stat -c %s "$work/gltfpack.glb")
row "gltfpack -noq" "$gs" "$gk" "$gb"
read -r ms mk_ < <(measure "$bin" build "$one/neutral.obj" "${extra[@]}" -o "$work/single.glb")
mb=$(stat -c %s "$work/single.glb")
row "morphkit build" "$ms" "$mk_" "$mb"
printf 'ratios morphkit / gltfpack: wall %.2fx, peak %.2fx, bytes %.2fx\n' \
  "$(echo "$ms / $gs" | bc -l)" "$(echo "$mk_ / $gk" | bc -l)" "$(echo "$mb / $gb" | bc -l)"

echo "--- rigs (morphkit build, float output)"
mk "ICT FaceKit: 26,719 positions x 10 targets" "$work/ict.glb" "$ict/generic_neutral_mesh.obj" --targets-dir "$ict" --scale 0.01
mk "ICT-like: 26,719 positions x 57 targets" "$work/ict57.glb" "$work/ict57/neutral.obj" --targets-dir "$work/ict57" --scale 0.01
mk "grid: 200,704 vertices x 52 targets" "$work/grid.glb" "$work/grid/neutral.obj" --targets-dir "$work/grid"
rm -rf "$work/grid" "$work/ict57" "$one"

if [ $huge = 1 ]; then
  echo "--- 1M vertices x 52 targets (one run)"
  node "$root/tools/bench/make_grid.mjs" "$work/huge" --side 1000 --count 52 >/dev/null
  runs=1 mk "grid: 1,000,000 vertices x 52 targets" "$work/huge.glb" "$work/huge/neutral.obj" --targets-dir "$work/huge"
  rm -rf "$work/huge"
fi
