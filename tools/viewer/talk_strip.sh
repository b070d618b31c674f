#!/usr/bin/env bash
# README's talking-head strip, docs/images/talk-strip.png: builds samples/rigs/talk.rig.json (the
# sample head's ARKit shapes, the 15 Oculus visemes mixed from them, the speech clips of
# samples/speech) as tools/demo.sh does, and renders frames of its 'hello' clip (from the Rhubarb
# file hello.tsv, 120 fps) in headless Chromium: one frame at the midpoint of a cue of each mouth
# shape, and one at the first blink (the clip plays over the timeline's blink clip).
#   tools/viewer/talk_strip.sh [OUT.png]    needs build/morphkit (tools/build.sh morphkit_cli) or $MORPHKIT_BIN
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
out=${1:-$root/docs/images/talk-strip.png}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"${MORPHKIT_BIN:-$root/build/morphkit}" build --rig "$root/samples/rigs/talk.rig.json" --quiet -o "$tmp/talk.glb"
# Cue midpoints x 120 fps: B 0.22 s, C 0.33, H 0.46, E 0.59, F 0.74, X 0.91, D 1.18, D + blink 1.5, G 2.35, A 3.54.
node "$root/tools/viewer/render.mjs" "$tmp/talk.glb" --clip hello --frames 26,40,55,71,89,109,142,180,282,425 \
  --cols 5 --size 240 --fit 0.5,0.86 --yaw 15 --out "$out"
