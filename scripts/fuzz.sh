#!/usr/bin/env bash
# Build the libFuzzer targets (fuzz/) with clang 14 and run each for a set time, one after
# another, one worker each. Findings are written to build-fuzz/artifacts/<target>/.
# Usage: scripts/fuzz.sh [TARGET|all] [SECONDS]
#   TARGET   network_yaml | matpower | design | all (default all)
#   SECONDS  wall time per target (default 600)
# Environment: FUZZ_BUILD_DIR (default build-fuzz), FUZZ_ARGS (extra libFuzzer flags),
#   FUZZ_NO_BUILD=1 (run the targets as last built).
# The working corpus stays outside the repository, in $FUZZ_BUILD_DIR/corpus/<target>; it is
# seeded from examples/, tests/data/bad/, tests/data/fuzz/<target>/, ../shared/spec/examples/
# and (MATPOWER) ../shared/cases/matpower/.
set -euo pipefail
cd "$(dirname "$0")/.."
which=${1:-all}
seconds=${2:-600}
build_dir=${FUZZ_BUILD_DIR:-build-fuzz}
shared=../shared

case "$which" in
  all) targets=(network_yaml matpower design) ;;
  network_yaml|matpower|design) targets=("$which") ;;
  *) echo "usage: scripts/fuzz.sh [network_yaml|matpower|design|all] [SECONDS]" >&2; exit 2 ;;
esac

if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCEDPLAN_BUILD_FUZZ=ON -DCEDPLAN_BUILD_TESTS=OFF
fi

# Seeds of one target into a fresh directory; inputs longer than max_len are left out.
seed() {
  local target=$1 max_len=$2 dir=$3
  rm -rf "$dir" && mkdir -p "$dir"
  local files=()
  case "$target" in
    network_yaml|design)
      files+=(examples/*.yaml tests/data/bad/*.yaml tests/data/bad/*.bin "$shared"/spec/examples/*.yaml) ;;
    matpower)
      files+=("$shared"/cases/matpower/*.m) ;;
  esac
  [ -d "tests/data/fuzz/$target" ] && files+=(tests/data/fuzz/"$target"/*)
  local f
  for f in "${files[@]}"; do
    [ -f "$f" ] && [ "$(stat -c %s "$f")" -le "$max_len" ] && cp "$f" "$dir/$(basename "$(dirname "$f")")_$(basename "$f")"
  done
  return 0
}

status=0
summary=()
for target in "${targets[@]}"; do
  case "$target" in
    network_yaml) max_len=4096; dict=fuzz/network_yaml.dict ;;
    design) max_len=4096; dict=fuzz/network_yaml.dict ;;
    matpower) max_len=40000; dict=fuzz/matpower.dict ;;
  esac
  [ "${FUZZ_NO_BUILD:-0}" = 1 ] || cmake --build "$build_dir" -j2 --target "fuzz_$target"
  corpus=$build_dir/corpus/$target
  seeds=$build_dir/seeds/$target
  artifacts=$build_dir/artifacts/$target
  log=$build_dir/fuzz_$target.log
  mkdir -p "$corpus" "$artifacts"
  seed "$target" "$max_len" "$seeds"
  echo "== fuzz_$target: $seconds s, corpus $corpus (+ $(ls "$seeds" | wc -l) seeds), log $log"
  # stdout closed (-close_fd_mask=1): libFuzzer reports on stderr, the libraries stay quiet.
  set +e
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build_dir/fuzz/fuzz_$target" "$corpus" "$seeds" -dict="$dict" -max_len="$max_len" -timeout=10 \
    -rss_limit_mb=2048 -max_total_time="$seconds" -print_final_stats=1 -close_fd_mask=1 \
    -artifact_prefix="$artifacts/" ${FUZZ_ARGS:-} 2>&1 | tee "$log" |
    grep --line-buffered -E "INITED|DONE|pulse|ERROR|SUMMARY|Test unit written|terminate called|what\(\)"
  rc=${PIPESTATUS[0]}
  set -e
  final=$(grep -E "^#[0-9]+[[:space:]]+DONE" "$log" | tail -1 || true)
  rate=$(grep -E "^stat::average_exec_per_sec" "$log" | awk '{print $2}' || true)
  runs=$(grep -E "^stat::number_of_executed_units" "$log" | awk '{print $2}' || true)
  rss=$(grep -E "^stat::peak_rss_mb" "$log" | awk '{print $2}' || true)
  if [ "$rc" -ne 0 ]; then status=1; final="FINDING (exit $rc), see $artifacts/ and $log"; fi
  summary+=("fuzz_$target: ${seconds} s, ${runs:-?} execs, ${rate:-?} execs/s, peak RSS ${rss:-?} MB, corpus $(ls "$corpus" | wc -l) files; $final")
done
echo
printf '%s\n' "${summary[@]}"
exit $status
