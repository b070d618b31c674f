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
cmake --install "$build" --prefix "$work/prefix-$this" --strip >/dev/null  # no debug info: 100s of MB

step "library-only $othername build ($work/lib-$othername)"
cmake -S "$src" -B "$work/lib-$othername" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O0 \
  -DMORPHKIT_SHARED=$other -DMORPHKIT_CLI=OFF -DBUILD_TESTING=OFF -DMORPHKIT_PYTHON=OFF >/dev/null
cmake --build "$work/lib-$othername" -j "$jobs" >/dev/null
rm -rf "$work/prefix-$othername"
cmake --install "$work/lib-$othername" --prefix "$work/prefix-$othername" --strip >/dev/null

# The installed CLI and Python module of this build run from the prefix.
if [ -x "$work/prefix-$this/bin/morphkit" ]; then
  "$work/prefix-$this/bin/morphkit" --version >/dev/null || fail "the installed CLI does not run"
fi
site=$(find "$work/prefix-$this" -path '*site-packages/morphkit/__init__.py' | head -1)
if [ -n "$site" ]; then
  step "$this: import morphkit from $(dirname "$(dirname "$site")")"
  (cd "$work" && PYTHONPATH=$(dirname "$(dirname "$site")") /usr/bin/python3 -c '
import morphkit, sys
assert morphkit.__file__.startswith(sys.argv[1]), morphkit.__file__
r = morphkit.build({"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "faces": [[0, 1, 2]]},
                   {"up": [[0, 0, 1], [1, 0, 0], [0, 1, 0]]})
assert r["glb"][:4] == b"glTF" and r["counts"]["targets"] == 1
' "$work/prefix-$this") || fail "the installed Python module"
fi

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
  "$work/cmake-$kind/draco_check" "$work/out-cmake-$kind/draco.glb" || fail "$kind: Draco write + read in one process"
  node "$src/tools/js/validate.mjs" "$work/out-cmake-$kind/draco.glb" >/dev/null || fail "validator on draco.glb"

  step "$kind: pkg-config"
  export PKG_CONFIG_PATH=$libdir/pkgconfig
  mkdir -p "$work/pc-$kind"
  if [ $kind = static ]; then
    flags=$(pkg-config --cflags --libs morphkit)  # no --static needed (issue 25)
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
    loaded=$(ldd "$work/pc-$kind/library_example")
    grep -qF "$libdir/libmorphkit.so" <<<"$loaded" || fail "the pkg-config program does not load $libdir/libmorphkit.so"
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
# No symbol of the libraries it embeds or links: tinygltf above all (Debian's libdraco exports an
# ABI-incompatible copy; ours is hidden), nor nlohmann, Draco, meshoptimizer or tinyobjloader types.
if grep -E 'tinygltf|nlohmann::|draco::|tinyobj::|meshopt_' "$work/exported.txt" >&2; then
  fail "$so exports symbols of its dependencies (above)"
fi
# Only the API: functions of namespace morphkit, and instantiations of standard templates over
# standard types that the compiler emits with default visibility (vague linkage, harmless).
if grep -v -E '^[0-9a-f]+ [A-Za-z] morphkit::' "$work/exported.txt" | grep -v -E 'std::|__gnu_cxx::' >&2; then
  fail "$so exports symbols outside namespace morphkit that are not standard-library instantiations (above)"
fi
step "ok: $(grep -c ' T morphkit::' "$work/exported.txt") API functions exported, none of tinygltf; static and shared, CMake and pkg-config"
