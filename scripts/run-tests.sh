#!/usr/bin/env bash
# The README's second command: install, build, run the whole test suite.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/install-deps.sh"
"$here/scripts/build.sh"
cd "$here/build"
ctest --output-on-failure -j "$(nproc)"
# The hardening stage: a sanitizer build of the loader/model/sensor tests and a bounded fuzz run
# of the scenario loader (docs/hardening.md; KOSMODYN_HARDENING=0 skips it).
"$here/tools/hardening.sh"
