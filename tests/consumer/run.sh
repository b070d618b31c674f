#!/usr/bin/env bash
# run.sh SOURCE_DIR BUILD_DIR: morphkit as a new user gets it (ctest runs this as `consumer`).
# 1. `cmake --install` BUILD_DIR (its linkage) into a fresh prefix; the other linkage comes from a
#    library-only build of SOURCE_DIR (-O0, no CLI, no tests: a few minutes on 2 cores, then
#    incremental), installed into a second prefix.
# 2. For each prefix: the examples of docs/library.md and README.md (cut out of the Markdown) built
#    with find_package(morphkit CONFIG REQUIRED) and, separately, with pkg-config; each program run,
#    and every .glb it writes checked by the Khronos validator (0 errors, 0 warnings).
# 3. The shared library: its SONAME, and `nm -D` lists the public API and no tinygltf symbol.
set -euo pipefail
src=$(cd "$1" && pwd)
build=$(cd "$2" && pwd)
work=$build/consumer
mkdir -p "$work"
jobs=${MORPHKIT_CONSUMER_JOBS:-2}
here=$src/tests/consumer
step() { echo "consumer: $*"; }
fail() { echo "consumer: FAILED: $*" >&2; exit 1; }

shared=$(sed -n 's/^MORPHKIT_SHARED:BOOL=//p' "$build/CMakeCache.txt")
case "$shared" in ON|on|1|TRUE|true) this=shared; other=OFF; othername=static ;; *) this=static; other=ON; othername=shared ;; esac

rm -rf "$work/prefix-$this"
step "cmake --install $build --prefix $work/prefix-$this ($this)"
cmake --install "$build" --prefix "$work/prefix-$this" >/dev/null

step "library-only $othername build ($work/lib-$othername)"
cmake -S "$src" -B "$work/lib-$othername" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O0 \
  -DMORPHKIT_SHARED=$other -DMORPHKIT_CLI=OFF -DBUILD_TESTING=OFF -DMORPHKIT_PYTHON=OFF >/dev/null
cmake --build "$work/lib-$othername" -j "$jobs" >/dev/null
rm -rf "$work/prefix-$othername"
cmake --install "$work/lib-$othername" --prefix "$work/prefix-$othername" >/dev/null

examples=$work/examples
mkdir -p "$examples"
"$here/extract.sh" "$src/docs/library.md" library_example.cpp >"$examples/library_example.cpp"
"$here/extract.sh" "$src/README.md" readme_example.cpp >"$examples/readme_example.cpp"
for f in library_example readme_example; do
  [ -s "$examples/$f.cpp" ] || fail "no '<!-- example: $f.cpp -->' code block found"
done

# Runs the two programs built in $1; their outputs go to $2.
run_examples() {
  local bin=$1 out=$2
  rm -rf "$out" && mkdir -p "$out"
  "$bin/library_example" "$out/library.glb" || fail "$bin/library_example"
  (cd "$src" && "$bin/readme_example" "$out/readme.glb") || fail "$bin/readme_example"
  node "$src/tools/js/validate.mjs" "$out/library.glb" "$out/readme.glb" >/dev/null ||
    { node "$src/tools/js/validate.mjs" "$out/library.glb" "$out/readme.glb"; fail "validator on $out"; }
}

for kind in static shared; do
  prefix=$work/prefix-$kind
  libdir=$prefix/lib
  [ -d "$libdir/pkgconfig" ] || libdir=$(dirname "$(find "$prefix" -name morphkit.pc | head -1)")/..
  step "$kind: find_package(morphkit CONFIG REQUIRED)"
  rm -rf "$work/cmake-$kind"
  cmake -S "$here" -B "$work/cmake-$kind" -DCMAKE_PREFIX_PATH="$prefix" -DEXAMPLES_DIR="$examples" >/dev/null
  cmake --build "$work/cmake-$kind" -j "$jobs" >/dev/null
  run_examples "$work/cmake-$kind" "$work/out-cmake-$kind"

  step "$kind: pkg-config"
  export PKG_CONFIG_PATH=$libdir/pkgconfig
  mkdir -p "$work/pc-$kind"
  if [ $kind = static ]; then
    flags=$(pkg-config --static --cflags --libs morphkit)
    # Only the static library is installed in this prefix: -lmorphkit finds libmorphkit.a.
    [ -e "$libdir/libmorphkit.a" ] || fail "no libmorphkit.a in $libdir"
  else
    flags="$(pkg-config --cflags --libs morphkit) -Wl,-rpath,$libdir"
  fi
  for f in library_example readme_example; do
    # shellcheck disable=SC2086
    g++ -std=c++17 -Wall -Wextra -Werror "$examples/$f.cpp" -o "$work/pc-$kind/$f" $flags
  done
  run_examples "$work/pc-$kind" "$work/out-pc-$kind"
  if [ $kind = shared ]; then
    ldd "$work/pc-$kind/library_example" | grep -q "$libdir/libmorphkit.so" || fail "the pkg-config program does not load $libdir/libmorphkit.so"
  fi
done

step "shared: SONAME and exported symbols"
so=$(find "$work/prefix-shared" -name 'libmorphkit.so.*.*.*' | head -1)
[ -n "$so" ] || fail "no libmorphkit.so.X.Y.Z installed"
soname=$(readelf -d "$so" | sed -n 's/.*Library soname: \[\(.*\)\]/\1/p')
[ "$soname" = "libmorphkit.so.0.1" ] || fail "SONAME is '$soname', not libmorphkit.so.0.1"
nm -D --defined-only "$so" | c++filt >"$work/exported.txt"
for f in 'morphkit::buildFile(' 'morphkit::buildFromArrays(' 'morphkit::importRig(' 'morphkit::inspectFile(' \
         'morphkit::sampleFile(' 'morphkit::encodeAsset('; do
  grep -qF "$f" "$work/exported.txt" || fail "$so does not export $f"
done
if grep -i tinygltf "$work/exported.txt" >&2; then fail "$so exports tinygltf symbols (above)"; fi
# Only the API: every exported function is in namespace morphkit (plus the ELF/C++ runtime's own).
if grep -v -E ' (morphkit::|_init$|_fini$|_edata$|_end$|__bss_start$)' "$work/exported.txt" | grep -E ' [TW] ' >&2; then
  fail "$so exports functions outside namespace morphkit (above)"
fi
step "ok: $(grep -c ' T ' "$work/exported.txt") API functions exported, none of tinygltf; static and shared, CMake and pkg-config"
