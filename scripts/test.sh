#!/usr/bin/env bash
# Install what is missing, build, and run the whole test suite under ctest.
# Usage: scripts/test.sh [BUILD_DIR]    (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
scripts/setup.sh "$build_dir"
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)"
