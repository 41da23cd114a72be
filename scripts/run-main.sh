#!/usr/bin/env bash
# The README's first command: install, build, and run the main job, the paper's nominal
# deployment (scenarios/paper/fig3_nominal.yaml) with its results and plots:
#   results/fig3_nominal/{timeseries.csv,summary.json,report.html}
#   results/fig3_no_hub_control/...   (the same program with k_theta = 0, paper Fig. 3d-3e)
#   results/fig3.png, results/fig3.svg (paper Fig. 3 panels, matplotlib)
#   results/adcs_day/...              (the textbook half: a day of three-axis wheel control,
#                                      scenarios/acs/adcs_day.yaml)
# With arguments, runs SCENARIO [OUT_DIR] instead.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# Only what the main job needs: no test frameworks, no browser, no test or benchmark build.
"$here/scripts/install-deps.sh" --main
"$here/scripts/build.sh" --main
if [ $# -gt 0 ]; then
  "$here/build/kosmodyn" run "$1" ${2:+--out "$2"}
  exit 0
fi
results="$here/results"
"$here/build/kosmodyn" run "$here/scenarios/paper/fig3_nominal.yaml" --out "$results/fig3_nominal"
"$here/build/kosmodyn" run "$here/scenarios/paper/fig3_no_hub_control.yaml" --out "$results/fig3_no_hub_control"
# The attitude-control half: one day of nadir hold with a reaction-wheel pyramid (book ch. 4).
"$here/build/kosmodyn" run "$here/scenarios/acs/adcs_day.yaml" --out "$results/adcs_day"
if [ -d "$here/build/python/kosmodyn" ]; then
  PYTHONPATH="$here/build/python" MPLBACKEND=Agg /usr/bin/python3 "$here/scripts/plot-fig3.py" \
    "$results/fig3_nominal" "$results/fig3_no_hub_control" "$results/fig3"
fi
echo "kosmodyn: results in $results/fig3_nominal and $results/adcs_day (open report.html in a browser)"
