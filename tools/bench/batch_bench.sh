#!/usr/bin/env bash
# Batch throughput (not a test): JOBS sample-size jobs (tools/batch_sample.mjs: VARIANTS variants of
# the bundled head, all 6 expressions, five option sets) run by `morphkit batch --jobs 2` and by a
# shell loop of `morphkit build` processes, one after the other in one run; prints jobs/s and CPU
# seconds of both, and of a second batch run with every job up to date (docs/batch.md,
# docs/benchmarks.md). The batch runs with --force so both do every job; it also hashes every input.
#   tools/bench/batch_bench.sh [BIN] [--jobs 200] [--variants 20] [--parallel 2]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin=$root/build/morphkit
jobs=200 variants=20 parallel=2
while [ $# -gt 0 ]; do
  case $1 in
    --jobs) jobs=$2; shift 2 ;;
    --variants) variants=$2; shift 2 ;;
    --parallel) parallel=$2; shift 2 ;;
    -*) echo "usage: batch_bench.sh [BIN] [--jobs N] [--variants N] [--parallel N]" >&2; exit 2 ;;
    *) bin=$1; shift ;;
  esac
done
work=$(mktemp -d /tmp/morphkit-batch-bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
node "$root/tools/batch_sample.mjs" "$work" --variants "$variants" --jobs "$jobs" >/dev/null
manifest=$work/manifest.jsonl
# The loop's commands: the same request as each manifest line, as `morphkit build` flags.
node -e '
const fs = require("fs"), path = require("path");
const [manifest, bin] = process.argv.slice(1);
const dir = path.dirname(manifest);
const flag = (k) => "--" + k.replace(/[A-Z]/g, (c) => "-" + c.toLowerCase());
for (const line of fs.readFileSync(manifest, "utf8").trim().split("\n")) {
  const l = JSON.parse(line);
  const opts = Object.entries(l.options || {}).map(([k, v]) => v === true ? flag(k) : flag(k) + " " + v).join(" ");
  console.log(`${bin} build ${dir}/${l.neutral} --targets-dir ${dir}/${l.targetsDir} ${opts} -o ${dir}/loop/${path.basename(l.output)}`);
}' "$manifest" "$bin" > "$work/loop.sh"
mkdir -p "$work/loop"
"$bin" batch "$manifest" --jobs "$parallel" >/dev/null 2>&1  # the OBJs into the page cache
now() { date +%s.%N; }
cpu() { awk '{ printf "%.2f", $1 + $2 }' "$work/cpu"; }  # user + system seconds of the command and its children
t0=$(now)
/usr/bin/time -f '%U %S' -o "$work/cpu" "$bin" batch "$manifest" --jobs "$parallel" --force \
  --report "$work/report.jsonl" 2>"$work/batch.err" || { cat "$work/batch.err" >&2; exit 1; }
t1=$(now); cpu_batch=$(cpu)
/usr/bin/time -f '%U %S' -o "$work/cpu" bash -e "$work/loop.sh" >/dev/null
t2=$(now); cpu_loop=$(cpu)
/usr/bin/time -f '%U %S' -o "$work/cpu" "$bin" batch "$manifest" --jobs "$parallel" 2>/dev/null  # all up to date
t3=$(now); cpu_skip=$(cpu)
# The loop's outputs are the batch's bytes (same requests, same bytes whatever the process).
for f in "$work"/loop/*.glb; do cmp -s "$f" "$work/out/$(basename "$f")" || { echo "differs: $f" >&2; exit 1; }; done
awk -v n="$jobs" -v p="$parallel" -v a="$t0" -v b="$t1" -v c="$t2" -v d="$t3" -v cores="$(nproc)" \
    -v cb="$cpu_batch" -v cl="$cpu_loop" -v cs="$cpu_skip" -v load="$(cut -d' ' -f1 /proc/loadavg)" 'BEGIN {
  printf "batch_bench: %d jobs (sample head variants, 6 targets), %d cores, load average %s at the end\n", n, cores, load
  printf "  morphkit batch --jobs %d --force: %.2f s, %.2f jobs/s (CPU %.2f s)\n", p, b - a, n / (b - a), cb
  printf "  shell loop of morphkit build:    %.2f s, %.2f jobs/s (CPU %.2f s)\n", c - b, n / (c - b), cl
  printf "  ratio batch/loop (jobs/s): %.2f\n", (c - b) / (b - a)
  printf "  morphkit batch again, all up to date: %.2f s, %.2f jobs/s (CPU %.2f s)\n", d - c, n / (d - c), cs }'
