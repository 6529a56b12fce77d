#!/usr/bin/env python3
"""oracle.kinematics: posec's velocities, accelerations and angular rates of every real BVH clip
against numpy, from the formulas in the README ("Kinematic quantities") alone.

For each clip, posec writes its world matrices (`--csv matrices`) and its quantities (`--csv
velocity,acceleration,angular-velocity,angular-acceleration`, in world axes, and the angular
velocity in the joints' own axes with `--frame local`). From the matrices this script takes each
joint's position and rotation (the columns normalised, then a quaternion by Shepperd's method), the
finite-difference weights of the polynomial through the stencil's frames (solved from the
Vandermonde system, not by Fornberg's recursion as posec does) and the rotation vectors of the
neighbours relative to the frame (the quaternion log), and compares within 1e-9 of each column's
largest value.

usage: kinematics_oracle.py POSEC DATA_DIR   ($POSEC_TEST_DATA, when set, replaces DATA_DIR)
"""
import csv
import io
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

TOLERANCE = 1e-9


def run(posec, *args):
    result = subprocess.run([posec, *args], capture_output=True, text=True, check=False)
    return result.returncode, result.stdout, result.stderr


def table(text):
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], rows[1:]


def quaternion(m):
    """Unit quaternion (x, y, z, w) of a rotation matrix, columns normalised first."""
    r = m / np.linalg.norm(m, axis=0)
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    if trace > 0:
        s = math.sqrt(trace + 1.0) * 2
        q = [(r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, 0.25 * s]
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2]) * 2
        q = [0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s, (r[2, 1] - r[1, 2]) / s]
    elif r[1, 1] > r[2, 2]:
        s = math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2]) * 2
        q = [(r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s, (r[0, 2] - r[2, 0]) / s]
    else:
        s = math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1]) * 2
        q = [(r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s, (r[1, 0] - r[0, 1]) / s]
    q = np.array(q)
    return q / np.linalg.norm(q)


def multiply(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array([aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz])


def conjugate(q):
    return np.array([-q[0], -q[1], -q[2], q[3]])


def log_map(q):
    if q[3] < 0:
        q = -q
    s = np.linalg.norm(q[:3])
    if s < 1e-300:
        return np.zeros(3)
    return q[:3] * (2 * math.atan2(s, q[3]) / s)


def weights(times, at, order):
    """w with Σ w_k f(t_k) = f^(order)(at) for every polynomial of degree < len(times)."""
    n = len(times)
    a = np.array([[(t - at) ** m for t in times] for m in range(n)])
    b = np.zeros(n)
    b[order] = math.factorial(order)
    return np.linalg.solve(a, b)


def stencil(i, n, order):
    """The README's frames: three (four for acceleration at an end), fewer for short clips."""
    if n == 1 or (order == 2 and n == 2):
        return []
    if n <= 3:
        return list(range(n))
    points = 3 if order == 1 else 4
    if i == 0:
        return list(range(points))
    if i == n - 1:
        return list(range(n - points, n))
    return [i - 1, i, i + 1]


def derivative(samples, times, i, order):
    s = stencil(i, len(times), order)
    if not s:
        return np.zeros(3)
    w = weights([times[k] for k in s], times[i], order)
    return sum(w[j] * (samples[k] - samples[i]) for j, k in enumerate(s))


def omega(quats, times, i, body):
    s = stencil(i, len(times), 1)
    if not s:
        return np.zeros(3)
    w = weights([times[k] for k in s], times[i], 1)
    total = np.zeros(3)
    for j, k in enumerate(s):
        if k != i:
            rel = multiply(conjugate(quats[i]), quats[k]) if body else multiply(quats[k], conjugate(quats[i]))
            total += w[j] * log_map(rel)
    return total


def check_clip(posec, path):
    status, text, err = run(posec, "convert", str(path), "-o", "-", "--to", "csv")
    if status != 0:
        return None  # the files posec refuses are the reader tests' business
    _, rows = table(text)
    joints = []
    for row in rows:
        if row[0] != "0":
            break
        joints.append(row[2])
    nj = len(joints)
    n = len(rows) // nj
    times = [float(rows[f * nj][1]) for f in range(n)]
    world = np.array([[float(v) for v in row[3:15]] for row in rows]).reshape(n, nj, 3, 4)
    positions = world[:, :, :, 3]
    quats = np.zeros((n, nj, 4))
    for j in range(nj):
        for f in range(n):
            q = quaternion(world[f, j, :, :3])
            previous = quats[f - 1, j] if f else np.array([0, 0, 0, 1.0])
            quats[f, j] = -q if np.dot(q, previous) < 0 else q

    quantities = "velocity,acceleration,angular-velocity,angular-acceleration"
    status, text, err = run(posec, "convert", str(path), "-o", "-", "--to", "csv", "--csv", quantities)
    if status != 0:
        sys.exit(f"{path.name}: posec failed: {err}")
    got = np.array([[float(v) for v in row[3:]] for row in table(text)[1]]).reshape(n, nj, 12)
    status, text, err = run(posec, "convert", str(path), "-o", "-", "--to", "csv", "--csv", "angular-velocity",
                            "--frame", "local")
    got_body = np.array([[float(v) for v in row[3:]] for row in table(text)[1]]).reshape(n, nj, 3)

    expected = np.zeros((n, nj, 12))
    expected_body = np.zeros((n, nj, 3))
    for j in range(nj):
        p = positions[:, j]
        q = quats[:, j]
        w = np.array([omega(q, times, f, False) for f in range(n)])
        for f in range(n):
            expected[f, j, 0:3] = derivative(p, times, f, 1)
            expected[f, j, 3:6] = derivative(p, times, f, 2)
            expected[f, j, 6:9] = w[f]
            expected[f, j, 9:12] = derivative(w, times, f, 1)
            expected_body[f, j] = omega(q, times, f, True)
    worst = 0.0
    for name, a, b in (("velocity", got[..., 0:3], expected[..., 0:3]), ("acceleration", got[..., 3:6], expected[..., 3:6]),
                       ("angular velocity", got[..., 6:9], expected[..., 6:9]),
                       ("angular acceleration", got[..., 9:12], expected[..., 9:12]),
                       ("body angular velocity", got_body, expected_body)):
        scale = max(1.0, float(np.abs(b).max()))
        error = float(np.abs(a - b).max()) / scale
        worst = max(worst, error)
        if error > TOLERANCE:
            f, j, c = np.unravel_index(np.argmax(np.abs(a - b)), a.shape)
            sys.exit(f"{path.name}: {name} differs by {error:.3g} of its scale at frame {f}, joint {joints[j]}: "
                     f"posec {a[f, j, c]!r}, oracle {b[f, j, c]!r}")
    return worst


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    posec, data = sys.argv[1], Path(os.environ.get("POSEC_TEST_DATA") or sys.argv[2])
    files = sorted(data.glob("*.bvh")) if data.is_dir() else []
    if not files:
        print(f"no real BVH files in {data} (set POSEC_TEST_DATA): oracle.kinematics skipped")
        sys.exit(77)
    checked = 0
    worst = 0.0
    for path in files:
        error = check_clip(posec, path)
        if error is not None:
            checked += 1
            worst = max(worst, error)
    print(f"oracle.kinematics: {checked} of {len(files)} real clips agree with the README's formulas "
          f"within {worst:.2g} of each quantity's scale (tolerance {TOLERANCE:g})")


if __name__ == "__main__":
    main()
