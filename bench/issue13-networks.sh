#!/usr/bin/env bash
# The networks of the issue 13 figures (docs/performance.md): generated meshes of N buses with
# N/3 lines beyond a spanning tree and an infinite bus (the scipy peer's Newton needs one), each
# with one scenario 'load-step' of 10 s: every bus with load pl_max/2, the inverters' P_Ref their
# own load plus an equal share of the passive buses' (flows everywhere, the grid ~0), then at
# t = 1 s every 10th bus's load up by 0.05 pl_max (the grid supplies the difference).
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
    function field(line, key,    v) { v = line; sub(".*" key ": ", "", v); sub(/[,}].*/, "", v); return v }
    NR == FNR {  # first pass: the passive buses load and the inverters that share it
      if ($0 ~ /^  - \{id: / && $0 ~ /kind: network/) passive += field($0, "pl_max") / 2
      if ($0 ~ /^  - \{id: / && $0 ~ /kind: inverter/) ++inverters
      next
    }
    /^  - \{id: / && $0 !~ /kind: infinite/ {
      id = field($0, "id"); pl = field($0, "pl_max")
      pload = pload sep_l id ": " pl / 2; sep_l = ", "
      if ($0 ~ /kind: inverter/) { pref = pref sep_r id ": " pl / 2 + passive / inverters; sep_r = ", " }
      if (++count % 10 == 0) { step = step sep_s id ": " 0.55 * pl; sep_s = ", " }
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
    }' "$file" "$file" > "$file.tmp"
  mv "$file.tmp" "$file"
  echo "$file"
done
