#!/usr/bin/env bash
# Configures and builds kosmodyn (Release) in build/.
# Usage: scripts/build.sh [--main] [extra cmake args]
#   --main: only what the main job runs: the kosmodyn CLI and the Python module (for the plots);
#           no tests, no benchmarks (the test command turns them back on in the same build/).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ "${1:-}" = "--main" ]; then
  shift
  cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release -DKOSMODYN_BUILD_TESTS=OFF -DKOSMODYN_BUILD_BENCH=OFF "$@" >/dev/null
  targets=(--target kosmodyn)
  if grep -q '^KOSMODYN_BUILD_PYTHON:BOOL=ON' "$here/build/CMakeCache.txt"; then targets+=(--target kosmodyn_python); fi
  cmake --build "$here/build" -j "$(nproc)" "${targets[@]}"
  exit 0
fi
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release -DKOSMODYN_BUILD_TESTS=ON -DKOSMODYN_BUILD_BENCH=ON "$@" >/dev/null
cmake --build "$here/build" -j "$(nproc)"
