#!/usr/bin/env bash
# The main job on the bundled sample: sets up, builds, turns samples/head (a generated head with
# Ekman's six expressions) into build/demo/head.glb, validates it and says how to look at it.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/setup.sh"
"$root/tools/build.sh" >/dev/null
cd "$root"
mkdir -p build/demo
timeline=samples/timelines/demo.json
anim=()
[ -f "$timeline" ] && anim=(--timeline "$timeline")
./build/morphkit build samples/head/neutral.obj --targets-dir samples/head "${anim[@]}" -o build/demo/head.glb
# A second output: the twelve FACS action units as targets (a small FACS rig), a clip each.
./build/morphkit build samples/head/neutral.obj --targets-dir samples/head/au --frames 12 --interpolation hermite \
  -o build/demo/facs.glb
# A third: the sample rig (docs/rig.md): an in-between, a corrective, left/right splits and a mirror.
./build/morphkit build --rig samples/rigs/head.rig.json -o build/demo/head-rig.glb && node tools/js/validate.mjs build/demo/head-rig.glb
node tools/js/validate.mjs build/demo/head.glb build/demo/facs.glb
./build/morphkit inspect build/demo/head.glb
cat <<TXT

The file: $root/build/demo/head.glb (and the FACS rig: $root/build/demo/facs.glb)
Look at it: ./build/morphkit view build/demo/head.glb   (or drop it into tools/viewer/index.html,
three.js editor, Babylon.js sandbox or Blender's glTF importer)
TXT
