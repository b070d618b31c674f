#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang++ ASan+UBSan into build-fuzz/ and runs each
# for SECONDS (default 60) on a scratch copy of its committed corpus (tests/fuzz/corpus/<target>).
# Fails when any target crashes, hangs past FUZZ_TIMEOUT seconds per input, or exceeds FUZZ_RSS_MB.
# Reproducers are saved in build-fuzz/crashes/<target>/. docs/testing.md explains the workflow.
#   tools/fuzz.sh [SECONDS] [TARGET...]      e.g. tools/fuzz.sh 600 gltf
# Environment: FUZZ_MERGE=1 merges new interesting inputs back into the committed corpus;
#              FUZZ_JOBS=N runs each target in N parallel workers (default 1); FUZZ_ARGS adds libFuzzer flags.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(obj mtl timeline gltf capture rig)
build="$root/build-fuzz"

cxx=${FUZZ_CXX:-$(command -v clang++-14 || command -v clang++)}
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
      -DMORPHKIT_FUZZ=ON -DBUILD_TESTING=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target $(printf 'fuzz_%s ' "${targets[@]}")

# Every report stops the run; leaks are reports too. Symbolized stacks for the crash notes.
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:allocator_may_return_null=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
for t in "${targets[@]}"; do
  corpus="$root/tests/fuzz/corpus/$t"
  work="$build/work/$t"
  crashes="$build/crashes/$t"
  rm -rf "$work" && mkdir -p "$work" "$crashes"
  cp -r "$corpus"/. "$work"/
  dict=()
  jobs=()
  [ "${FUZZ_JOBS:-1}" -gt 1 ] && jobs=(-jobs="$FUZZ_JOBS" -workers="$FUZZ_JOBS")
  [ -f "$root/tests/fuzz/$t.dict" ] && dict=(-dict="$root/tests/fuzz/$t.dict")
  echo "fuzz: $t for ${seconds}s (corpus $(ls "$corpus" | wc -l) files)"
  log="$build/$t.log"
  if "$build/tests/fuzz/fuzz_$t" "$work" "${dict[@]}" -max_total_time="$seconds" \
       -timeout="${FUZZ_TIMEOUT:-20}" -rss_limit_mb="${FUZZ_RSS_MB:-1024}" -max_len="${FUZZ_MAX_LEN:-65536}" \
       "${jobs[@]}" -print_final_stats=1 \
       -artifact_prefix="$crashes/" ${FUZZ_ARGS:-} >"$log" 2>&1; then
    grep -E '^(stat::number_of_executed_units|stat::peak_rss_mb)|DONE|cov:' "$log" | tail -3 | sed "s/^/fuzz: $t: /"
  else
    status=1
    echo "fuzz: $t FAILED (log: $log; reproducers in $crashes):"
    grep -E 'ERROR: |runtime error|SUMMARY|Test unit written|#[0-9]+ 0x' "$log" | head -25 | sed 's/^/  /'
  fi
  if [ "${FUZZ_MERGE:-0}" = 1 ]; then
    "$build/tests/fuzz/fuzz_$t" -merge=1 "$corpus" "$work" "${dict[@]}" -max_len="${FUZZ_MAX_LEN:-65536}" >/dev/null 2>&1 || true
  fi
done
exit $status
