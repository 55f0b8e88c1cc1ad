#!/usr/bin/env bash
# Install what is missing (Debian 12 packages only), then configure and build cedplan.
# Idempotent: packages already present are not touched; the build is incremental.
# Usage: scripts/setup.sh [BUILD_DIR]    (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}

packages=(
  g++ cmake make pkg-config      # toolchain
  libyaml-cpp-dev                # YAML input
  nlohmann-json3-dev             # JSON output
  libvalijson-dev                # JSON Schema validation of the input
  libcli11-dev                   # command line
  libeigen3-dev                  # linear algebra
  libboost-graph-dev             # max-flow (Theorem 3.1 cut check)
  libsundials-dev                # CVODE stiff integration (verification simulation)
  coinor-libclp-dev              # linear programs (stress scenarios, LP bounds)
  catch2                         # tests (Catch2 v2)
  jq python3                     # the tutorials read JSON with them; python3 also checks screenshots
  parallel                       # GNU parallel: batch --shard across processes (docs/batch.md, its test)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# CEDPLAN_CMAKE_ARGS adds configuration options (scripts/test.sh --sanitize uses it).
# shellcheck disable=SC2086
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo ${CEDPLAN_CMAKE_ARGS:-} >/dev/null
cmake --build "$build_dir" -j "$(nproc)" >/dev/null
echo "setup: built $build_dir/cedplan" >&2
