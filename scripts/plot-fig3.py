#!/usr/bin/env python3
"""Paper Fig. 3 panels (PNG and SVG) from two `kosmodyn run` folders: the nominal program and
the same program without hub control (k_theta = 0). Used by scripts/run-main.sh.
Usage: plot-fig3.py NOMINAL_DIR NO_HUB_CONTROL_DIR OUT_STEM"""
import sys

import kosmodyn
import kosmodyn.plot

if len(sys.argv) != 4:
    sys.exit(__doc__)
nominal = kosmodyn.Run.from_files(sys.argv[1] + "/timeseries.csv")
free_hub = kosmodyn.Run.from_files(sys.argv[2] + "/timeseries.csv")
kosmodyn.plot.fig3(nominal, free_hub, save=sys.argv[3])
print("kosmodyn: plots " + sys.argv[3] + ".png, " + sys.argv[3] + ".svg")
