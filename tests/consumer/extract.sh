#!/usr/bin/env bash
# extract.sh MARKDOWN NAME: prints the fenced code block that follows the line `<!-- example: NAME -->`.
set -euo pipefail
awk -v want="<!-- example: $2 -->" '
  $0 == want { armed = 1; next }
  armed && /^```/ { if (inside) exit; inside = 1; next }
  inside { print }
' "$1"
