#!/usr/bin/env python3
"""Reads DIR/campaign.h5 with h5py and checks it against DIR/runs.jsonl (the journal).

Usage: check_h5py.py CAMPAIGN_DIR. Run by MonteCarloStore.H5pyReadsTheStoreAndAgreesWithTheJournal.
Exit 0: every value agrees; 1: a difference (printed); 77: h5py is not installed."""
import json
import math
import sys

try:
    import h5py
    import numpy as np
except ImportError as e:  # pragma: no cover
    print(f"SKIPPED: {e} (Debian: apt-get install python3-h5py)")
    sys.exit(77)

d = sys.argv[1]
rows = {}
with open(f"{d}/runs.jsonl", encoding="utf-8") as f:
    for line in f:
        if line.endswith("\n"):
            r = json.loads(line)
            rows.setdefault(r["index"], r)
rows = [rows[i] for i in sorted(rows)]
bad = []


def expect(cond, what):
    if not cond:
        bad.append(what)


def num(v):
    if isinstance(v, bool):
        return float(v)
    return float(v) if isinstance(v, (int, float)) else math.nan


def equal(a, b):
    return (math.isnan(a) and math.isnan(b)) or a == b


with h5py.File(f"{d}/campaign.h5", "r") as h:
    expect(h.attrs["format"] == "kosmodyn campaign hdf5 1", "format attribute")
    expect(int(h.attrs["runs"]) == len(rows), "runs attribute")
    expect(json.loads(h.attrs["identity"])["seed"] == 7, "identity attribute (JSON text)")
    agg = json.loads(h.attrs["aggregate"])
    expect(agg["successes"] == sum(r["success"] for r in rows), "aggregate successes")
    runs = h["runs"]
    index = runs["index"][:]
    expect(index.dtype == np.int64 and list(index) == [r["index"] for r in rows], "index")
    success = runs["success"][:]
    expect(success.dtype == np.bool_, f"success is numpy bool (got {success.dtype})")
    expect(list(success) == [r["success"] for r in rows], "success")
    expect(list(runs["status"].asstr()[:]) == [r["status"] for r in rows], "status")
    expect(list(runs["reason"].asstr()[:]) == [r["reason"] for r in rows], "reason")
    expect(list(runs["reason_class"].asstr()[:]) == [r["reason_class"] for r in rows], "reason_class")
    params = runs["parameters"]
    for name, ds in params.items():
        base, _, k = name.partition("[")
        for i, r in enumerate(rows):
            v = r["parameters"][base]
            want = num(v[int(k[:-1])]) if k else num(v)
            expect(equal(float(ds[i]), want), f"parameter {name} run {i}: {ds[i]} != {want}")
    expect(sorted(params) == ["hub.k_theta", "separation.omega0[0]", "separation.omega0[1]", "separation.omega0[2]"],
           f"parameter columns {sorted(params)}")
    metrics = runs["metrics"]
    for name, ds in metrics.items():
        if ds.dtype.kind == "O":
            vals = list(ds.asstr()[:])
            for i, r in enumerate(rows):
                expect(vals[i] == r["metrics"].get(name, ""), f"text metric {name} run {i}")
            continue
        for i, r in enumerate(rows):
            want = num(r["metrics"].get(name))
            expect(equal(float(ds[i]), want), f"metric {name} run {i}: {ds[i]} != {want}")
    series = h["series"]
    grid = series["grid"][:]
    expect(series["grid"].attrs["unit"] == "s", "grid unit")
    longest = max(len(r["series"]["grid"]) for r in rows)
    expect(len(grid) == longest, "grid length")
    for link, ds in series.items():
        if link == "grid":
            continue
        name = ds.attrs.get("name", link)
        expect(ds.shape == (len(rows), len(grid)), f"{name} shape {ds.shape}")
        expect(ds.chunks is not None and ds.compression == "gzip" and ds.shuffle, f"{name} chunked, gzip, shuffle")
        m = ds[:]
        for i, r in enumerate(rows):
            vals = [num(v) for v in r["series"]["signals"][name]["values"]]
            vals += [math.nan] * (len(grid) - len(vals))
            for k, want in enumerate(vals):
                if not equal(float(m[i, k]), want):
                    expect(False, f"series {name} run {i} point {k}: {m[i, k]} != {want}")
                    break
    nseries, nparams, nmetrics = len(series) - 1, len(params), len(metrics)

if bad:
    print("h5py: %d difference(s):" % len(bad))
    for b in bad[:20]:
        print("  " + b)
    sys.exit(1)
print(f"h5py: {len(rows)} runs, {nparams} parameters, {nmetrics} metrics, {nseries} series of "
      f"{len(grid)} points agree with runs.jsonl (h5py {h5py.__version__})")
