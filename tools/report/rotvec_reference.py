#!/usr/bin/env python3
"""Gyro-only reference for the BROAD trials, standard library only.

R[k] = R[k-1] exp([(w[k] - b) dt]x), no accelerometer; b is the mean gyro over
the rest before the first `movement` = 1 row, the initial tilt from the mean
specific force there (R = Rx(pitch) Ry(roll), heading 0). Prints the
inclination RMS over the `movement` rows, degrees, the figure `flexnav run
--mode gyro3d` is compared with.

    tools/report/rotvec_reference.py TRIAL.csv...
"""
import csv
import math
import sys


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def expm(v):
    th = math.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2)
    k = [[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]]
    kk = mat_mul(k, k)
    if th < 1e-12:
        a, b = 1.0, 0.5
    else:
        a, b = math.sin(th) / th, (1 - math.cos(th)) / th ** 2
    return [[(i == j) + a * k[i][j] + b * kk[i][j] for j in range(3)] for i in range(3)]


def rotation(roll, pitch, yaw):
    sr, cr = math.sin(roll), math.cos(roll)
    sp, cp = math.sin(pitch), math.cos(pitch)
    sy, cy = math.sin(yaw), math.cos(yaw)
    rz = [[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]]
    rx = [[1, 0, 0], [0, cp, -sp], [0, sp, cp]]
    ry = [[cr, 0, sr], [0, 1, 0], [-sr, 0, cr]]
    return mat_mul(mat_mul(rz, rx), ry)


def trial(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    num = lambda r, k: float(r[k]) if r[k] != "" else None
    first = next(i for i, r in enumerate(rows) if r["movement"] == "1")
    rest = rows[:first]
    mean = lambda k: sum(float(r[k]) for r in rest) / len(rest)
    b = [mean("gyro_x"), mean("gyro_y"), mean("gyro_z")]
    f = [mean("acc_x"), mean("acc_y"), mean("acc_z")]
    r = rotation(math.atan2(-f[0], f[2]), math.atan2(f[1], math.hypot(f[0], f[2])), 0.0)
    sq, n = 0.0, 0
    for prev, row in zip(rows, rows[1:]):
        dt = float(row["t"]) - float(prev["t"])
        w = [(float(row[k]) - b[i]) * dt for i, k in enumerate(("gyro_x", "gyro_y", "gyro_z"))]
        r = mat_mul(r, expm(w))
        truth = [num(row, k) for k in ("true_roll", "true_pitch", "true_yaw")]
        if row["movement"] == "1" and truth[0] is not None:
            t = rotation(*truth)
            # Up in the body frame is the third row of R (R^T z).
            dot = sum(r[2][i] * t[2][i] for i in range(3))
            sq += math.acos(max(-1.0, min(1.0, dot))) ** 2
            n += 1
    return math.degrees(math.sqrt(sq / n))


if __name__ == "__main__":
    for p in sys.argv[1:]:
        print("%-40s rotation-vector %6.3f" % (p.split("/")[-1].rsplit(".", 1)[0], trial(p)))
