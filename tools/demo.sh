#!/usr/bin/env bash
# The main job on the bundled sample: sets up, builds the CLI, turns samples/head (a generated head
# with Ekman's six expressions) into build/demo/head.glb, makes the talking head (its ARKit shapes,
# the Oculus visemes made from them and two speech clips: build/demo/talk.glb), validates them and
# says how to look at them.
# One line per step with the time it took; the build shows CMake's own progress.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

cat <<TXT
demo: the first run on a fresh Debian 12 machine takes roughly 10-15 minutes on 2 cores; installing
demo: the Debian packages and npm modules (tools/setup.sh: everything the tests need too) takes most
demo: of it, building the CLI about 3-5 minutes. Later runs take a few seconds.
TXT
started=$SECONDS
steps=8
n=0
# step TITLE COMMAND...: "demo: [n/8] TITLE", the command's own output, then "demo: [n/8] done in S s".
step() {
  local title=$1 t=$SECONDS
  shift
  n=$((n + 1))
  echo "demo: [$n/$steps] $title"
  "$@"
  echo "demo: [$n/$steps] done in $((SECONDS - t)) s"
}

step "installing Debian packages and npm modules when missing (tools/setup.sh)" "$root/tools/setup.sh"
step "building the morphkit CLI (build/morphkit)" "$root/tools/build.sh" morphkit_cli
mkdir -p build/demo
timeline=samples/timelines/demo.json
anim=()
[ -f "$timeline" ] && anim=(--timeline "$timeline")
step "samples/head -> build/demo/head.glb" \
  ./build/morphkit build samples/head/neutral.obj --targets-dir samples/head "${anim[@]}" -o build/demo/head.glb
# A second output: the twelve FACS action units as targets (a small FACS rig), a clip each.
step "samples/head/au -> build/demo/facs.glb (twelve FACS action units)" \
  ./build/morphkit build samples/head/neutral.obj --targets-dir samples/head/au --frames 12 --interpolation hermite \
  -o build/demo/facs.glb
step "samples/rigs/head.rig.json -> build/demo/head-rig.glb (in-between, corrective, splits, mirror)" \
  ./build/morphkit build --rig samples/rigs/head.rig.json -o build/demo/head-rig.glb
# The talking head: samples/head/arkit (ARKit jaw, mouth, tongue and blink shapes), the 15 Oculus
# visemes mixed from them (--add-visemes oculus), and the clips of samples/speech/talk.timeline.json:
# 'hello' from a Rhubarb Lip Sync file (over a blink clip), 'hello-azure' from Azure TTS blend-shape frames.
step "samples/rigs/talk.rig.json -> build/demo/talk.glb (ARKit shapes, Oculus visemes, Rhubarb and Azure speech clips)" \
  ./build/morphkit build --rig samples/rigs/talk.rig.json -o build/demo/talk.glb
step "validating all four with the Khronos glTF-Validator" \
  ./build/morphkit validate build/demo/head.glb build/demo/facs.glb build/demo/head-rig.glb build/demo/talk.glb
step "what build/demo/head.glb holds (morphkit inspect)" ./build/morphkit inspect build/demo/head.glb
cat <<TXT

demo: finished in $((SECONDS - started)) s.
The file: $root/build/demo/head.glb (the FACS rig: build/demo/facs.glb; the sample rig: build/demo/head-rig.glb;
the talking head: build/demo/talk.glb, clips 'hello' and 'hello-azure')
Look at it: ./build/morphkit view build/demo/head.glb   (or drop it into tools/viewer/index.html,
three.js editor, Babylon.js sandbox or Blender's glTF importer)
TXT
