#!/usr/bin/env python3
"""Writes a copy of a sensor log as if the IMU had been mounted rotated.

    rotate_mount.py IN.csv OUT.csv AXIS DEG

AXIS is x, y, z or three comma-separated numbers (any direction; it is
normalised). The new body frame is the old one turned by DEG about AXIS:
gyro and accelerometer vectors become C·v, with C the rotation taking old
body coordinates to new ones, and the truth attitude R (body to nav, Euler
angles by R = Rz(yaw)·Rx(pitch)·Ry(roll), roll about body y, pitch about
body x) becomes R·Cᵀ. Positions are unchanged. An estimator that does not
assume how its IMU is mounted scores the same tilt and heading errors on
every variant (both are those of the error rotation, which a fixed turn of
the body frame leaves alone); mount.sh scores them.
"""
import csv
import math
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "report"))
from rotvec_reference import mat_mul as mul, rotation as euler_to_matrix  # noqa: E402


def axis_angle(axis, deg):
    n = math.sqrt(sum(a * a for a in axis))
    x, y, z = (a / n for a in axis)
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    t = 1.0 - c
    # The rotation turning vectors by DEG about AXIS; coordinates in the
    # turned frame are its transpose applied to the old coordinates.
    rot = [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ]
    return [[rot[j][i] for j in range(3)] for i in range(3)]


def apply(m, v):
    return [sum(m[i][k] * v[k] for k in range(3)) for i in range(3)]


def matrix_to_euler(r):
    pitch = math.asin(max(-1.0, min(1.0, r[2][1])))
    roll = math.atan2(-r[2][0], r[2][2])
    yaw = math.atan2(-r[0][1], r[1][1])
    return roll, pitch, yaw


def parse_axis(text):
    named = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
    if text in named:
        return named[text]
    parts = [float(p) for p in text.split(",")]
    if len(parts) != 3 or not any(parts):
        sys.exit(f"AXIS must be x, y, z or three numbers not all 0, not {text!r}")
    return parts


def turn(row, columns, c):
    if all(row[i] != "" for i in columns):
        for i, v in zip(columns, apply(c, [float(row[i]) for i in columns])):
            row[i] = repr(v)


def main() -> None:
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    src, dst = sys.argv[1], sys.argv[2]
    c = axis_angle(parse_axis(sys.argv[3]), float(sys.argv[4]))
    c_t = [[c[j][i] for j in range(3)] for i in range(3)]
    with open(src, newline="") as f, open(dst, "w", newline="") as g:
        rows, out = csv.reader(f), csv.writer(g, lineterminator="\n")
        header = next(rows)
        out.writerow(header)
        gyro = [header.index(n) for n in ("gyro_x", "gyro_y", "gyro_z")]
        acc = [header.index(n) for n in ("acc_x", "acc_y", "acc_z")]
        names = ("true_roll", "true_pitch", "true_yaw")
        truth = [header.index(n) for n in names] if all(n in header for n in names) else []
        for row in rows:
            turn(row, gyro, c)
            turn(row, acc, c)
            if truth and all(row[i] != "" for i in truth):
                r = mul(euler_to_matrix(*(float(row[i]) for i in truth)), c_t)
                for i, v in zip(truth, matrix_to_euler(r)):
                    row[i] = repr(v)
            out.writerow(row)


if __name__ == "__main__":
    main()
