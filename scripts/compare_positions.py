#!/usr/bin/env python3
"""Compares two positions CSVs (frame,bone,x,y,z, as `kinema positions` writes) row by row
and prints the worst difference in figure heights, as tests/bvh_test.cpp measures it: the
largest coordinate difference over every (frame, bone) row, over the largest extent of the
EXPECTED file's first frame (whichever axis is up; the extent of the positions, not of a
rest pose, since a BVH's rest pose need not stand). Exits 1 if it is over TOLERANCE (in
heights) or the two files do not hold the same rows, 2 on unreadable input.

    scripts/compare_positions.py EXPECTED.csv ACTUAL.csv [TOLERANCE]
"""
import csv
import math
import sys


def fail(message):
    print(message, file=sys.stderr)
    sys.exit(2)


def read_rows(path):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        next(reader, None)  # header: frame,bone|joint,x,y,z
        rows = {}
        for line, record in enumerate(reader, start=2):
            if len(record) != 5:
                fail(f"{path}:{line}: expected 5 fields, got {len(record)}")
            try:
                rows[(int(record[0]), record[1])] = tuple(float(v) for v in record[2:])
            except ValueError as e:
                fail(f"{path}:{line}: {e}")
    return rows


def main():
    if len(sys.argv) not in (3, 4):
        fail(__doc__.strip().splitlines()[-1].strip())
    expected, actual = read_rows(sys.argv[1]), read_rows(sys.argv[2])
    tolerance = float(sys.argv[3]) if len(sys.argv) == 4 else 1e-4
    if not expected:
        fail(f"{sys.argv[1]}: no rows")

    first = min(frame for frame, _ in expected)
    first_frame = [p for (frame, _), p in expected.items() if frame == first]
    height = max(max(p[a] for p in first_frame) - min(p[a] for p in first_frame) for a in range(3))

    missing = sorted(expected.keys() - actual.keys())
    extra = sorted(actual.keys() - expected.keys())
    worst, worst_row = 0.0, None
    for key in expected.keys() & actual.keys():
        difference = max(abs(e - a) for e, a in zip(expected[key], actual[key]))
        if not math.isfinite(difference) or difference > worst:
            worst, worst_row = difference, key
    in_heights = worst / height if height > 0 else math.inf
    where = f" (frame {worst_row[0]}, {worst_row[1]})" if worst_row else ""
    print(f"worst {in_heights:.3e} heights = {worst:.3e} length units{where}; "
          f"height {height:.6g}; {len(expected)} rows")
    ok = in_heights <= tolerance
    for name, keys in (("missing from the second file", missing),
                       ("not in the first file", extra)):
        if keys:
            ok = False
            shown = ", ".join(f"{f}:{b}" for f, b in keys[:5])
            print(f"  {len(keys)} rows {name}: {shown}{' ...' if len(keys) > 5 else ''}")
    sys.exit(0 if ok else 1)


main()
