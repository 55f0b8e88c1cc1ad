#!/usr/bin/env bash
# Follow the tutorials as a newcomer would: run every ```sh block of docs/tutorial-*.md, in order,
# from a scratch copy of the repository root (examples/ and tests/ linked, build/cedplan linked to
# the binary under test, ../shared beside it), and check each block's exit code. A block whose
# first line is `# exit N` must exit with N; every other block must exit 0. Blocks run with
# `bash -e -o pipefail`, so any failing command in a block fails it.
#
# Usage: scripts/check-tutorials.sh [BUILD_DIR | path/to/cedplan] [docs/tutorial-X.md ...]
#   default: build, every docs/tutorial-*.md
# Exit 0 when every block behaved, 1 otherwise. A tutorial needing a tool that is not installed
# (jq, python3) is reported as skipped.
set -uo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
target=${1:-build}
[ $# -gt 0 ] && shift
case $target in /*) ;; *) target=$repo/$target ;; esac
if [ -f "$target" ] && [ -x "$target" ]; then bin=$target; else bin=$target/cedplan; fi
[ -x "$bin" ] || { echo "check-tutorials: no cedplan binary at $bin" >&2; exit 2; }
shared=$(cd "$repo/../shared" 2>/dev/null && pwd) || { echo "check-tutorials: ../shared not found beside $repo" >&2; exit 2; }

tutorials=("$@")
if [ ${#tutorials[@]} -eq 0 ]; then tutorials=("$repo"/docs/tutorial-*.md); fi

# blocks FILE: every ```sh block, each followed by a line holding only a NUL-free separator.
blocks() {
  awk '
    /^```sh[[:space:]]*$/ { inside = 1; next }
    /^```/ && inside { inside = 0; print "\036"; next }
    inside { print }
  ' "$1"
}

failures=0
for tutorial in "${tutorials[@]}"; do
  name=$(basename "$tutorial")
  work=$(mktemp -d)
  mkdir -p "$work/repo/build"
  ln -s "$bin" "$work/repo/build/cedplan"
  ln -s "$repo/examples" "$work/repo/examples"
  ln -s "$repo/tests" "$work/repo/tests"
  ln -s "$shared" "$work/shared"

  text=$(blocks "$tutorial")
  missing=""
  for tool in jq python3; do
    if printf '%s' "$text" | grep -qw "$tool" && ! command -v "$tool" >/dev/null; then missing+=" $tool"; fi
  done
  if [ -n "$missing" ]; then
    echo "SKIP $name: needs$missing (apt-get install$missing)"
    rm -rf "$work"
    continue
  fi

  start=$(date +%s.%N)
  count=0
  ok=1
  block=""
  while IFS= read -r line; do
    if [ "$line" = $'\036' ]; then
      count=$((count + 1))
      expected=0
      first=$(printf '%s\n' "$block" | head -n 1)
      if [[ $first =~ ^#\ exit\ ([0-9]+) ]]; then expected=${BASH_REMATCH[1]}; fi
      log=$work/block-$count.log
      (cd "$work/repo" && bash -e -o pipefail -c "$block") >"$log" 2>&1
      code=$?
      if [ "$code" -ne "$expected" ]; then
        echo "FAIL $name: block $count exited $code, expected $expected:"
        printf '%s\n' "$block" | sed 's/^/    $ /'
        tail -n 20 "$log" | sed 's/^/    | /'
        ok=0
        break
      fi
      block=""
    else
      block+="$line"$'\n'
    fi
  done <<<"$text"
  elapsed=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.1f", e - s }')
  if [ "$ok" -eq 1 ]; then
    if [ "$count" -eq 0 ]; then echo "FAIL $name: no sh blocks"; failures=$((failures + 1)); else echo "ok   $name: $count blocks in $elapsed s"; fi
  else
    failures=$((failures + 1))
  fi
  rm -rf "$work"
done
[ "$failures" -eq 0 ]
