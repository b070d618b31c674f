#!/usr/bin/env bash
# Two morphkit binaries side by side in one run (not a test): the ICT-like 57-target rig built by
# each in turn, RUNS times, alternating so that machine noise falls on both; prints each median wall
# time and the ratio NEW / OLD. For "no slower than the parent commit" checks (docs/benchmarks.md).
#   tools/bench/compare_speed.sh OLD_BIN NEW_BIN [--runs 7] [-- EXTRA BUILD OPTIONS]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
old=${1:?usage: compare_speed.sh OLD_BIN NEW_BIN [--runs N] [-- OPTIONS]}
new=${2:?usage: compare_speed.sh OLD_BIN NEW_BIN [--runs N] [-- OPTIONS]}
shift 2
runs=7 extra=()
while [ $# -gt 0 ]; do
  case $1 in
    --runs) runs=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "usage: compare_speed.sh OLD_BIN NEW_BIN [--runs N] [-- OPTIONS]" >&2; exit 2 ;;
  esac
done
ict=${ICT:-$root/../shared/data/ict-facekit}
work=$(mktemp -d /tmp/morphkit-compare.XXXXXX)
trap 'rm -rf "$work"' EXIT
node "$root/tools/bench/make_rig.mjs" "$work/ict57" --count 57 --ict "$ict" >/dev/null
args=("$work/ict57/neutral.obj" --targets-dir "$work/ict57" --scale 0.01 "${extra[@]}")
once() {  # bin -> wall seconds of one build
  /usr/bin/time -f '%e' -o "$work/t" "$1" build "${args[@]}" -o "$work/out.glb" >/dev/null 2>"$work/err" ||
    { cat "$work/err" >&2; exit 1; }
  cat "$work/t"
}
"$old" build "${args[@]}" -o "$work/warm.glb" >/dev/null 2>&1  # the OBJs into the page cache
o=() n=()
for _ in $(seq "$runs"); do o+=("$(once "$old")"); n+=("$(once "$new")"); done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }
mo=$(median "${o[@]}") mn=$(median "${n[@]}")
echo "ICT-like 57 targets x 26,719 positions, $runs runs each, alternating; $(nproc) cores"
echo "old $old: median ${mo} s (${o[*]})"
echo "new $new: median ${mn} s (${n[*]})"
printf 'ratio new / old: %.3f\n' "$(echo "$mn / $mo" | bc -l)"
