#!/bin/bash
# The l(0) map of docs/tether_planar.md §4: the Table 1 program with k_theta = 0
# (scenarios/paper/fig3_no_hub_control.yaml) run for several initial lengths with `kosmodyn run`.
# Usage (from the repository root, after building): docs/derivations/l0_map.sh [path/to/kosmodyn]
# The output grid is coarsened to 0.5 s (the tabulated minima are minima over the samples).
set -euo pipefail
KOS=${1:-build/kosmodyn}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf "%-7s %-9s %-10s %-7s %-10s %-12s %s\n" "l0[m]" "completed" "l(t2)[m]" "stalls" "minF_brk" "thd-w_end" "failure"
for l0 in 0.01 0.1 0.5 1 1.5 2 3 5 7 10 15 17 20 30 50; do
  sed -e "s/^  length: 20 m/  length: $l0 m/" -e "s/output_interval: 0.05 s/output_interval: 0.5 s/" \
    scenarios/paper/fig3_no_hub_control.yaml > "$tmp/s.yaml"
  "$KOS" run "$tmp/s.yaml" --out "$tmp/out" > /dev/null 2>&1 || true
  python3 - "$l0" "$tmp/out/summary.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[2]))["results"]
f = lambda v, fmt: (fmt % v) if v is not None else "-"
w = r["at_t_end"]["theta_dot_radps"]
print("%-7s %-9s %-10s %-7d %-10s %-12s %s" % (sys.argv[1], r["completed"], f(r["end_of_braking"]["length_m"], "%.1f"),
      r["reel_stalls"], f(r["min_tension_N_by_phase"]["brake"], "%.3f"), f(None if w is None else w - 0.1, "%+.4f"), r["failure"]))
PY
done
