#!/usr/bin/env bash
# Install what is missing, build, and run the whole test suite under ctest.
# Usage: scripts/test.sh [--sanitize] [BUILD_DIR]
#   --sanitize  a Debug build with AddressSanitizer + UndefinedBehaviorSanitizer (default dir build-asan)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--sanitize" ]; then
  shift
  build_dir=${1:-build-asan}
  CEDPLAN_CMAKE_ARGS="-DCEDPLAN_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug" scripts/setup.sh "$build_dir"
else
  build_dir=${1:-build}
  scripts/setup.sh "$build_dir"
fi
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)"
