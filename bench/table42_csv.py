#!/usr/bin/env python3
"""Thesis Table 4.2's network as PorePy CSV: m axis-parallel squares per axis at (j + 1/2)/m
of the unit cube, each slightly larger than the cube (3m fractures).

Usage: table42_csv.py M > net.csv
"""
import sys

m = int(sys.argv[1])
lo, hi = -0.01, 1.01
print("0,0,0,1,1,1")
for j in range(m):
    c = (j + 0.5) / m
    print(",".join(map(repr, [c, lo, lo, c, hi, lo, c, hi, hi, c, lo, hi])))
    print(",".join(map(repr, [lo, c, lo, hi, c, lo, hi, c, hi, lo, c, hi])))
    print(",".join(map(repr, [lo, lo, c, hi, lo, c, hi, hi, c, lo, hi, c])))
