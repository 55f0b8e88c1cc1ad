#!/usr/bin/env bash
# The networks of the issue 13 figures (docs/performance.md): generated meshes of N buses with
# N/3 lines beyond a spanning tree and an infinite bus (the scipy peer's Newton needs one), each
# with one scenario 'load-step' of 10 s: every inverter bus with load pl_max/2 and P_Ref equal to
# it, then at t = 1 s every 10th bus's load up by 0.2 pl_max (the grid supplies the difference).
#   bench/issue13-networks.sh [CEDPLAN_BINARY] [OUTPUT_DIR] [N...]   (default 1000 3000 10000)
set -euo pipefail
binary=${1:-build/cedplan}
out=${2:-/tmp/issue13}
shift 2 || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(1000 3000 10000)
mkdir -p "$out"
for n in "${sizes[@]}"; do
  "$binary" generate --buses "$n" --extra-lines $((n / 3)) --infinite-bus --seed 1 --prefix "mesh$n" -o "$out" > /dev/null
  file="$out/mesh$n-1.yaml"
  awk '
    /^  - \{id: / {
      id = $0; sub(/.*id: /, "", id); sub(/,.*/, "", id)
      pl = $0; sub(/.*pl_max: /, "", pl); sub(/[,}].*/, "", pl)
      inverter = $0 ~ /kind: inverter/
      if (inverter) { pref = pref sep_r id ": " pl / 2; pload = pload sep_r id ": " pl / 2; sep_r = ", " }
      if ($0 !~ /kind: infinite/ && ++count % 10 == 0) { step = step sep_s id ": " (inverter ? 0.7 : 0.2) * pl; sep_s = ", " }
    }
    { print }
    END {
      print "scenarios:"
      print "  - name: load-step"
      print "    duration: 10.0"
      print "    initial:"
      print "      pref: {" pref "}"
      print "      pload: {" pload "}"
      print "    steps:"
      print "      - at: 1.0"
      print "        pload: {" step "}"
    }' "$file" > "$file.tmp"
  mv "$file.tmp" "$file"
  echo "$file"
done
