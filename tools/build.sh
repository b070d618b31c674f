#!/usr/bin/env bash
# Configures and builds morphkit into build/ (used by demo.sh and test.sh).
#   tools/build.sh [TARGET...]   # default: everything; demo.sh builds only morphkit_cli
# CMake's own progress lines show; the configure step's output does not (it is long and rarely useful).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" >/dev/null
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build "$root/build" -j "$(nproc)" "${targets[@]}"
