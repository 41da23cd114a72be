#!/usr/bin/env bash
# The README's first command: install, build, run the default scenario.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/install-deps.sh"
"$here/scripts/build.sh"
scenario="${1:-$here/scenarios/paper/fig3_nominal.yaml}"
out="${2:-$here/results/fig3_nominal}"
"$here/build/kosmodyn" run "$scenario" --out "$out"
echo "kosmodyn: results in $out"
