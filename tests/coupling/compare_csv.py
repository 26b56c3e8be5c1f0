#!/usr/bin/env python3
"""Compares the numeric columns of two CSV files with the same header.

    compare_csv.py A B TOLERANCE [COLUMN_REGEX]

The difference of each column is taken relative to that column's largest
magnitude in A (so that values crossing zero do not blow up); prints the
largest one with its column and row, and exits 1 if it exceeds TOLERANCE
(0 = bitwise). Non-numeric cells must be equal. Used by the coupling tests
(two-way reproduces the uncoupled run, 1 rank against 2, reuse on and off).
"""
import csv
import re
import sys


def main():
    a_path, b_path, tolerance = sys.argv[1], sys.argv[2], float(sys.argv[3])
    pattern = re.compile(sys.argv[4] if len(sys.argv) > 4 else ".*")
    a = list(csv.reader(open(a_path)))
    b = list(csv.reader(open(b_path)))
    if a[0] != b[0]:
        sys.exit(f"{a_path} and {b_path} have different headers")
    if len(a) != len(b):
        sys.exit(f"{a_path} has {len(a)} lines, {b_path} {len(b)}")
    columns = [j for j, name in enumerate(a[0]) if pattern.search(name)]
    scale = {}
    for j in columns:
        values = []
        for row in a[1:]:
            try:
                values.append(abs(float(row[j])))
            except ValueError:
                pass
        scale[j] = max(values) if values and max(values) > 0 else 1.0
    worst, where = 0.0, "none"
    for i, (ra, rb) in enumerate(zip(a[1:], b[1:]), start=2):
        for j in columns:
            try:
                x, y = float(ra[j]), float(rb[j])
            except ValueError:
                if ra[j] != rb[j]:
                    sys.exit(f"line {i}, {a[0][j]}: '{ra[j]}' against '{rb[j]}'")
                continue
            d = abs(x - y) / scale[j]
            if d > worst or (tolerance == 0 and x != y):
                worst, where = max(d, worst), f"{a[0][j]} line {i}: {x} against {y}"
    print(f"largest relative difference {worst:.3e} ({where})")
    if worst > tolerance or (tolerance == 0 and where != "none"):
        sys.exit(f"above the tolerance {tolerance}")


main()
