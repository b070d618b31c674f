#!/usr/bin/env bash
# The whole test suite: sets up, builds, runs every test (unit, end-to-end, JavaScript, the hostile
# catalogue) through ctest; then the same unit tests, a bounded subset of the end-to-end tests and the
# hostile catalogue against an ASan+UBSan build (build-asan/, any report fails); then every libFuzzer
# target for MORPHKIT_FUZZ_SECONDS (default 60) each on its committed corpus (tools/fuzz.sh).
# MORPHKIT_FUZZ_SECONDS=0 skips the fuzz stage; MORPHKIT_SANITIZE_RUN=0 skips the ASan+UBSan stage
# (for a quick local run; CI runs both, docs/testing.md).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
started=$SECONDS
echo "test: about 35-45 minutes on 2 cores (on a fresh machine the package installs add 10 or more)"
echo "test: [1/5] installing Debian packages and npm modules when missing (tools/setup.sh)"
"$root/tools/setup.sh"
echo "test: [2/5] building everything (build/)"
"$root/tools/build.sh"
status=0
echo "test: [3/5] every test through ctest ($((SECONDS - started)) s so far)"
(cd "$root/build" && ctest --output-on-failure -j "$(nproc)" "$@") || status=1

if [ "${MORPHKIT_SANITIZE_RUN:-1}" != 0 ]; then
  echo "test: [4/5] ASan+UBSan build (build-asan) and its tests ($((SECONDS - started)) s so far)"
  cmake -S "$root" -B "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMORPHKIT_SANITIZE=ON >/dev/null
  cmake --build "$root/build-asan" -j "$(nproc)" --target morphkit_tests morphkit_cli
  # Reports are fatal (-fno-sanitize-recover=all); leaks count too.
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  # From its own folder: the tests find their files relative to __FILE__, which a compiler cache
  # with a base_dir (ccache) makes relative to the build folder.
  (cd "$root/build-asan/tests" && ./morphkit_tests) || status=1
  # A bounded subset of the end-to-end tests: the error paths, the plain build and the animation
  # paths; the slow engine and browser tests (three.js, Blender, Chromium) only run in release above.
  (cd "$root/build-asan" && ctest --output-on-failure -j "$(nproc)" \
      -R '^(e2e_(errors|build|animation|obj_edge_cases|texture)|hostile)$') || status=1
fi

if [ "${MORPHKIT_FUZZ_SECONDS:-60}" != 0 ]; then
  echo "test: [5/5] every fuzz target for ${MORPHKIT_FUZZ_SECONDS:-60} s ($((SECONDS - started)) s so far)"
  env -u ASAN_OPTIONS -u UBSAN_OPTIONS "$root/tools/fuzz.sh" "${MORPHKIT_FUZZ_SECONDS:-60}" || status=1
fi
echo "test: finished in $((SECONDS - started)) s: $([ $status = 0 ] && echo passed || echo FAILED)"
exit $status
