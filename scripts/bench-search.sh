#!/usr/bin/env bash
# Issue 4 search benchmark: import the MATPOWER cases and run `search --mode minimal` with each
# method, printing set size, proof/gap, wall time and peak memory (/usr/bin/time -v).
# Usage: scripts/bench-search.sh [BUILD_DIR] [TIME_LIMIT_S]
set -uo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build}/cedplan
limit=${2:-55}
cases=../shared/cases/matpower
work=$(mktemp -d)
"$bin" import matpower "$cases/case33bw.m" --include-out-of-service -o "$work/case33bw.yaml" 2>/dev/null
for c in case69 case118 case300; do "$bin" import matpower "$cases/$c.m" -o "$work/$c.yaml" 2>/dev/null; done
printf '%-9s %-9s %5s %6s %7s %4s %5s %8s %9s\n' case method lines size proven gap lb wall_s peak_MiB
for c in case33bw case69 case118 case300; do
  for m in faithful tightened lp; do
    out="$work/$c.$m.json"
    /usr/bin/time -f '%e %M' -o "$work/time" "$bin" search "$work/$c.yaml" --mode minimal --method "$m" \
      --time-limit "$limit" -o "$out" 2>/dev/null
    read -r wall kb < "$work/time"
    lines=$(grep -c '^  - {from' "$work/$c.yaml")
    row=$(python3 -c "import json,sys; d=json.load(open('$out')); print(d['upper_bound'], d['proven'], d['gap'], d['lower_bound'])" 2>/dev/null || echo "- - - -")
    read -r size proven gap lb <<<"$row"
    printf '%-9s %-9s %5s %6s %7s %4s %5s %8s %9s\n' "$c" "$m" "$lines" "$size" "$proven" "$gap" "$lb" "$wall" "$((kb / 1024))"
  done
done
rm -rf "$work"
