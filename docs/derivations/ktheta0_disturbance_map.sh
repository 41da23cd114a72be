#!/bin/bash
# The disturbance map of docs/tether_spatial.md ("k_theta = 0 in the spatial model"): the Fig. 6
# data (scenarios/paper/spatial_ktheta0.yaml) with the three Fig. 5 disturbances scaled by s
# (transverse omega_0 = (0.05 s, -0.05 s), CM offset 0.2 s m along x_c, J_zc = 320 (1 + 0.1 s)),
# with k_theta = 0 and, for comparison, k_theta = -100, for several initial lengths l0.
# Usage (from the repository root, after building): docs/derivations/ktheta0_disturbance_map.sh [path/to/kosmodyn] [scales] [l0s]
set -euo pipefail
KOS=${1:-build/kosmodyn}
SCALES=${2:-"0 1 2 3 4"}
L0S=${3:-"0.01 0.2"}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf "%-5s %-5s %-7s %-9s %-8s %-8s %-8s %-8s %s\n" "l0[m]" "s" "k_theta" "t_end[s]" "a_surf" "alpha_c" "spin" "sym" "verdict"
for l0 in $L0S; do
  for s in $SCALES; do
    for kt in 0 -100; do
      python3 - "$s" "$kt" "$l0" > "$tmp/s.yaml" <<'PY'
import sys
s, kt, l0 = float(sys.argv[1]), sys.argv[2], sys.argv[3]
print(f"""name: ktheta0_map
kind: tether_spatial
integrator: {{method: dop853, rtol: 1.0e-8, atol: 1.0e-9}}
run: {{t_final: 2500 s, output_interval: 1 s}}
hub: {{mass: 200 kg, radius: 2 m, inertia: {{value: [320, 320, {320 * (1 + 0.1 * s)}], unit: kg m^2}}, cm_offset: {{value: [{0.2 * s}, 0, 0], unit: m}}, k_theta: {kt} kg m^2/s}}
satellites: {{count: 3, model: rigid, mass: 20 kg, inertia: {{value: [0.32, 0.32, 0.32], unit: kg m^2}}, size: 0.2 m, rate_damping: -0.1 kg m^2/s}}
nominal: {{l0: {l0} m}}
separation: {{omega0: {{value: [{0.05 * s}, {-0.05 * s}, 0.1], unit: rad/s}}}}
orbit: {{altitude: 500 km}}""")
PY
      "$KOS" run "$tmp/s.yaml" --out "$tmp/out" --no-report > /dev/null 2>&1 || true
      python3 - "$l0" "$s" "$kt" "$tmp/out/summary.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[4]))["results"]
m = r["metrics"]
print("%-5s %-5s %-7s %-9.1f %-8.3f %-8.3f %-8.4f %-8.3f %s" % (sys.argv[1], sys.argv[2], sys.argv[3], m["t_end_s"],
      m["max_alpha_surface_rad"], m["max_alpha_hub_rad"], m["final_spin_rate_radps"], m["final_symmetry_error_rad"], r["verdict"]))
PY
    done
  done
done
