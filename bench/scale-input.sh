#!/usr/bin/env bash
# Loader scaling on trivial generated networks: N buses in a radial chain (bus 1 an inverter,
# the rest passive network buses), for N = 1e4 1e5 1e6 by default.
# Prints N, file size, wall time, peak memory and the exit code of `cedplan validate`.
#   bench/scale-input.sh [CEDPLAN_BINARY] [N...]
# Extra options for validate (e.g. limits) go in $VALIDATE_OPTIONS.
set -euo pipefail
binary=${1:-build/cedplan}
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(10000 100000 1000000)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

chain() {  # chain N > FILE
  awk -v n="$1" 'BEGIN {
    print "cedplan: 1"; print "name: chain of " n " buses"; print "buses:"
    print "  - {id: 1, kind: inverter, R: 0.3, D_load: 0.001, pg_min: -1.0, pg_max: 1.0, pl_max: 1.0}"
    for (i = 2; i <= n; ++i) print "  - {id: " i ", kind: network, D_load: 0.01, pl_max: 0.0}"
    print "lines:"
    for (i = 2; i <= n; ++i) print "  - {from: " i - 1 ", to: " i ", B: 2.0, pmax: 1.5}"
  }'
}

printf '%-8s %-10s %-8s %-8s %-10s %s\n' buses bytes wall_s cpu_s peak_MiB exit
for n in "${sizes[@]}"; do
  chain "$n" > "$dir/chain.yaml"
  bytes=$(stat -c %s "$dir/chain.yaml")
  set +e
  # shellcheck disable=SC2086
  /usr/bin/time -f '%e %U %S %M' -o "$dir/time" "$binary" validate ${VALIDATE_OPTIONS:-} "$dir/chain.yaml" \
    > /dev/null 2> "$dir/err"
  code=$?
  set -e
  read -r wall user sys kib < <(tail -n 1 "$dir/time")
  cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }')
  printf '%-8s %-10s %-8s %-8s %-10s %s\n' "$n" "$bytes" "$wall" "$cpu" "$((kib / 1024))" "$code"
  [ "$code" -eq 0 ] || { sed -n 1p "$dir/err" | cut -c1-200; echo; }
done
