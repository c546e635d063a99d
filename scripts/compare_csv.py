#!/usr/bin/env python3
"""Compare two `uam run`-style CSVs column by column (by header name).

usage: compare_csv.py REFERENCE.csv OTHER.csv [--tol 1e-9] [--relative]

Every column of REFERENCE must be in OTHER, the row counts must be equal, and
every value must agree within `tol`: absolute, or with --relative
|a - b| <= tol * max(1, |a|) (NaN equals NaN). Prints the largest difference
and the column it is in; exits 1 on failure.
"""

import argparse
import csv
import math
import sys


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(x) for x in r] for r in rows[1:]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("reference")
    ap.add_argument("other")
    ap.add_argument("--tol", type=float, default=1e-9)
    ap.add_argument("--relative", action="store_true")
    a = ap.parse_args()
    ha, ra = load(a.reference)
    hb, rb = load(a.other)
    missing = [n for n in ha if n not in hb]
    if missing:
        sys.exit(f"columns missing in {a.other}: {missing}")
    if len(ra) != len(rb):
        sys.exit(f"row counts differ: {len(ra)} vs {len(rb)}")
    idx = [hb.index(n) for n in ha]
    worst = (0.0, ha[0], 0)
    identical = 0
    for k, (x, y) in enumerate(zip(ra, rb)):
        for j, n in enumerate(ha):
            u, v = x[j], y[idx[j]]
            if math.isnan(u) and math.isnan(v):
                identical += 1
                continue
            d = abs(u - v)
            if a.relative:
                d /= max(1.0, abs(u))
            if math.isnan(d):
                d = math.inf
            if d == 0.0:
                identical += 1
            if d > worst[0]:
                worst = (d, n, k)
    total = len(ra) * len(ha)
    what = "relative diff" if a.relative else "|diff|"
    print(f"{len(ra)} rows x {len(ha)} columns: max {what} = {worst[0]:.3g} "
          f"(column {worst[1]}, row {worst[2]}); {identical}/{total} values identical")
    if worst[0] > a.tol:
        sys.exit(f"FAIL: max {what} {worst[0]:.3g} > {a.tol:g}")


if __name__ == "__main__":
    main()
