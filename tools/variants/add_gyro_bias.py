#!/usr/bin/env python3
"""Writes a copy of a sensor log with a constant gyro bias added.

    add_gyro_bias.py IN.csv OUT.csv BIAS_DEG_S

The bias goes onto gyro_x, gyro_y and gyro_z with signs +, -, + (a turn-on
offset differs per axis in sign as in size). A log whose gyro powers up
further off than its robot's still_rate_deg_s is what the navigator's
turn-on bias bound (`turn_on_bias_deg_s`) is for; run.sh scores a folder of
logs with and without such a bias.
"""
import csv
import math
import sys

SIGNS = (1.0, -1.0, 1.0)


def main() -> None:
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    src, dst, bias_deg_s = sys.argv[1], sys.argv[2], float(sys.argv[3])
    bias = math.radians(bias_deg_s)
    with open(src, newline="") as f, open(dst, "w", newline="") as g:
        rows, out = csv.reader(f), csv.writer(g, lineterminator="\n")
        header = next(rows)
        out.writerow(header)
        columns = [header.index(c) for c in ("gyro_x", "gyro_y", "gyro_z")]
        for row in rows:
            for sign, i in zip(SIGNS, columns):
                if row[i] != "":
                    row[i] = repr(float(row[i]) + sign * bias)
            out.writerow(row)


if __name__ == "__main__":
    main()
