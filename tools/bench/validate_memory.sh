#!/usr/bin/env bash
# validate's time and memory on large GLBs (not a test; docs/limits.md, "validate bytes"): a truthful
# GLB of each size (a header, a JSON chunk naming one buffer, a BIN chunk of zeros; sparse, so it
# costs no disk) is validated with --max-validate-bytes raised to fit it; prints the seconds and the
# peak RSS of the largest process (GNU time's %M: node's, which holds the validator's copies).
#   tools/bench/validate_memory.sh [BIN] [SIZE_MB ...]     (default sizes: 100 500 1500)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin=$root/build/morphkit
if [ $# -gt 0 ] && [ -x "$1" ]; then bin=$1; shift; fi
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(100 500 1500)
work=$(mktemp -d /tmp/morphkit-validate-bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
printf '%-10s %10s %12s %s\n' "MB" "seconds" "peak MB" "verdict"
for mb in "${sizes[@]}"; do
  file=$work/z$mb.glb
  /usr/bin/python3 - "$file" "$mb" <<'EOF'
import json, struct, sys
path, mb = sys.argv[1], int(sys.argv[2])
bin_len = mb * 1000 * 1000 // 4 * 4
text = json.dumps({"asset": {"version": "2.0"}, "buffers": [{"byteLength": bin_len}]}).encode()
text += b" " * (-len(text) % 4)
total = 12 + 8 + len(text) + 8 + bin_len
with open(path, "wb") as f:
    f.write(struct.pack("<III", 0x46546C67, 2, total))
    f.write(struct.pack("<II", len(text), 0x4E4F534A) + text)
    f.write(struct.pack("<II", bin_len, 0x004E4942))
    f.truncate(total)
EOF
  size=$(stat -c %s "$file")
  /usr/bin/time -o "$work/time" -f '%e %M' "$bin" validate --max-validate-bytes "$size" "$file" >"$work/out" 2>&1 || true
  read -r secs kb < <(tail -1 "$work/time")
  verdict=$(head -1 "$work/out")
  printf '%-10s %10s %12s %s\n' "$mb" "$secs" "$((kb / 1024))" "${verdict#morphkit: }"
  rm -f "$file"
done
