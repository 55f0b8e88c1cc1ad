#!/usr/bin/env bash
# Regenerate tests/data/golden/*.json from the built binary (review the diff like code).
# Usage: scripts/update-goldens.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build}/cedplan
while read -r example name rest; do
  case "$example" in ''|'#'*) continue ;; esac
  if [ -z "$rest" ]; then args=("$name"); else read -r -a args <<<"$rest"; fi
  cmd=${args[0]}
  out=tests/data/golden/$example.$name.json
  "$bin" "$cmd" "examples/$example.yaml" "${args[@]:1}" >"$out" || [ $? -eq 1 ]
  echo "wrote $out"
done < scripts/golden-cases.txt
