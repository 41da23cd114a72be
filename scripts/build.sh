#!/usr/bin/env bash
# Configures and builds kosmodyn (Release) in build/. Usage: scripts/build.sh [extra cmake args]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$here/build" -j "$(nproc)"
