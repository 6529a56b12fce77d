#!/usr/bin/env python3
"""Residuals of a `posec ik` solution, as an independent FK sees them.

Usage:
    ik_residuals.py SKELETON.json SOLVED.pose.csv TARGETS.csv ACTUAL.csv
                    [--joints a,b] [--tol 1e-6] [--angle-tol 1e-6] [--height H]
                    [--expect DOF=VALUE ...] [--dof-tol X] [--report REPORT.csv [--reached-only]]

TARGETS.csv is what `posec ik` was asked to reach (a world CSV: frame,time,joint,x,y,z
or the matrices form m00..m33); ACTUAL.csv is closed_form_fk.py's world CSV of
SKELETON.json + SOLVED.pose.csv, in the same form.  Checked:
  * every (frame, joint) of TARGETS (or of --joints) is in ACTUAL, and the same frames;
  * position residual <= tol x H, H = the largest extent along one axis of all the
    joints of TARGETS' first frame (not the diagonal: the smaller, so the stricter), or --height;
  * matrices form: the angle between the target and the actual rotation (of a matrix that
    scales or shears, its polar factor: see rotation()) <= angle-tol radians;
  * every DoF value of SOLVED.pose.csv is finite and within its limits in SKELETON.json
    (both in the skeleton's units, so compared as written, with no slack: a clamping
    solver writes the bound itself);
  * --expect DOF=VALUE: that DoF (skeleton units) within dof-tol of VALUE in every frame;
  * --report (posec ik --report): posec's own residuals of each (frame, effector) agree with
    these within tol x H and angle-tol, and each it calls reached is within tol x H and
    angle-tol here: what must hold even where posec stops at a local minimum (--reached-only:
    only this, the two bounds above then binding only what posec calls reached).
Prints one summary line; exit 0 all hold, 1 some do not, 2 unreadable input.
Standard library only.
"""

import argparse
import csv
import json
import math
import sys


class Bad(Exception):
    pass


def read_world(path):
    """{(frame, joint): (position, 3x3 or None)}, in file order."""
    with open(path, newline="", encoding="utf-8") as f:
        rows = [r for r in csv.reader(f) if r]
    if not rows:
        raise Bad(f"{path}: empty")
    head = [h.strip() for h in rows[0]]
    if head[:3] != ["frame", "time", "joint"]:
        raise Bad(f"{path}: header must start frame,time,joint")
    matrices = head[3:] == [f"m{r}{c}" for r in range(4) for c in range(4)]
    if not matrices and head[3:] != ["x", "y", "z"]:
        raise Bad(f"{path}: neither x,y,z nor m00..m33 columns")
    out = {}
    for ln, r in enumerate(rows[1:], start=2):
        if len(r) != len(head):
            raise Bad(f"{path}:{ln}: {len(r)} cells, {len(head)} expected")
        nums = [float(c) for c in r[3:]]
        if not all(math.isfinite(x) for x in nums):
            raise Bad(f"{path}:{ln}: NaN or Inf")
        if matrices:
            m = [nums[4 * i:4 * i + 4] for i in range(3)]
            out[(int(r[0]), r[2])] = ((m[0][3], m[1][3], m[2][3]), [row[:3] for row in m])
        else:
            out[(int(r[0]), r[2])] = (tuple(nums), None)
    return out, matrices


def rotation(m):
    """The rotation of a 3x3: m itself when it is one, else its polar factor (the closest
    orthogonal matrix; Newton's R <- (R + R^-T) / 2). Columns made unit, as docs/formats.md says
    of a target, is the same for a scale along the joint's axes, but is no rotation once a shear or
    a scale along another axis is left in (the showcase's joints below `stretch`)."""
    r = [row[:] for row in m]
    for _ in range(100):
        (a, b, c), (d, e, f), (g, h, i) = r
        det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
        cof = [[e * i - f * h, f * g - d * i, d * h - e * g],
               [c * h - b * i, a * i - c * g, b * g - a * h],
               [b * f - c * e, c * d - a * f, a * e - b * d]]
        n = [[(r[x][y] + cof[x][y] / det) / 2 for y in range(3)] for x in range(3)]
        done = max(abs(n[x][y] - r[x][y]) for x in range(3) for y in range(3)) < 1e-15
        r = n
        if done:
            break
    return r


def rotation_angle(a, b):
    """Angle between the rotations of a and b: 2 asin(|Ra - Rb|_F / 2 sqrt 2), exact for
    rotations, with no cancellation at small angles (as acos of the trace has)."""
    ra, rb = rotation(a), rotation(b)
    d = math.sqrt(sum((ra[i][j] - rb[i][j]) ** 2 for i in range(3) for j in range(3)))
    return 2.0 * math.asin(min(1.0, d / (2.0 * math.sqrt(2.0))))


def check_pose(skel_path, pose_path, expect, dof_tol, problems):
    """Limits, finiteness and --expect of the solved pose; returns the number of values read."""
    with open(skel_path, encoding="utf-8") as f:
        skel = json.load(f)
    limits = {}
    for j in skel["joints"]:
        for d, mm in j.get("limits", {}).items():
            limits[j["name"] + "." + d] = (float(mm[0]), float(mm[1]))
    with open(pose_path, newline="", encoding="utf-8") as f:
        rows = [r for r in csv.reader(f) if r]
    head = [h.strip() for h in rows[0]]
    lead = 1 if head[0] in ("time", "frame") else 0
    names = head[lead:]
    dofs = set(names)
    for d in expect:
        if d not in dofs:
            problems.append(f"--expect {d}: not a column of {pose_path}")
    count = 0
    for fi, r in enumerate(rows[1:]):
        if len(r) != len(head):
            problems.append(f"frame {fi}: {len(r)} cells, {len(head)} expected")
        for name, cell in zip(names, r[lead:]):
            if cell.strip() == "":
                continue    # the rest value, which the skeleton itself keeps in its limits
            x = float(cell)
            count += 1
            if not math.isfinite(x):
                problems.append(f"frame {fi}: {name} = {cell}")
            elif name in limits and not limits[name][0] <= x <= limits[name][1]:
                problems.append(f"frame {fi}: {name} = {x!r} outside {list(limits[name])}")
            if name in expect and not abs(x - expect[name]) <= dof_tol:
                problems.append(f"frame {fi}: {name} = {x!r}, expected {expect[name]!r} "
                                f"(|d| = {abs(x - expect[name]):.3g} > {dof_tol:g})")
    return count


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("skeleton")
    ap.add_argument("poses")
    ap.add_argument("targets")
    ap.add_argument("actual")
    ap.add_argument("--joints", help="only these joints of TARGETS (comma-separated)")
    ap.add_argument("--tol", type=float, default=1e-6)
    ap.add_argument("--angle-tol", type=float, default=1e-6)
    ap.add_argument("--height", type=float)
    ap.add_argument("--expect", action="append", default=[], metavar="DOF=VALUE")
    ap.add_argument("--dof-tol", type=float, default=0.0)
    ap.add_argument("--report")
    ap.add_argument("--reached-only", action="store_true",
                    help="the tolerances bind only what the report calls reached (a local minimum is allowed)")
    a = ap.parse_args()
    try:
        want, want_m = read_world(a.targets)
        got, got_m = read_world(a.actual)
        if want_m and not got_m:
            raise Bad(f"{a.actual}: matrices needed to check the orientations of {a.targets}")
        expect = {}
        for e in a.expect:
            d, _, v = e.partition("=")
            expect[d] = float(v)
        problems = []
        nvalues = check_pose(a.skeleton, a.poses, expect, a.dof_tol, problems)
    except (Bad, OSError, ValueError, KeyError, IndexError) as e:
        print(f"ik_residuals: error: {e}", file=sys.stderr)
        return 2

    first = [p for (fi, _), (p, _) in want.items() if fi == 0]
    h = a.height or max((max(p[i] for p in first) - min(p[i] for p in first) for i in range(3)),
                        default=0.0)
    if not h > 0:
        print("ik_residuals: error: targets' first frame has no extent: give --height", file=sys.stderr)
        return 2
    joints = a.joints.split(",") if a.joints else None
    frames = {fi for fi, _ in want}
    if {fi for fi, _ in got} != frames:
        problems.append(f"frames: targets {len(frames)}, actual {len({fi for fi, _ in got})}")
    worst_p, worst_a = (0.0, None), (0.0, None)
    compared = set()
    residual = {}
    for key, (p, m) in want.items():
        if joints is not None and key[1] not in joints:
            continue
        if key not in got:
            problems.append(f"frame {key[0]} joint {key[1]}: not in {a.actual}")
            continue
        compared.add(key[1])
        q, n = got[key]
        d = math.dist(p, q)
        residual[key] = (d, None)
        if d >= worst_p[0]:
            worst_p = (d, key)
        if m is not None:
            t = rotation_angle(m, n)
            residual[key] = (d, t)
            if t >= worst_a[0]:
                worst_a = (t, key)
    if joints is not None and set(joints) - compared:
        problems.append(f"joints not in the targets: {sorted(set(joints) - compared)}")
    if a.reached_only and not a.report:
        problems.append("--reached-only needs --report")
    if worst_p[0] > a.tol * h and not a.reached_only:
        problems.append(f"position residual {worst_p[0]:.3g} > {a.tol:g} x H")
    if worst_a[1] is not None and worst_a[0] > a.angle_tol and not a.reached_only:
        problems.append(f"orientation residual {worst_a[0]:.3g} rad > {a.angle_tol:g}")

    disagree = 0
    if a.report:
        try:
            with open(a.report, newline="", encoding="utf-8") as f:
                rows = list(csv.DictReader(f))
        except OSError as e:
            print(f"ik_residuals: error: {e}", file=sys.stderr)
            return 2
        for r in rows:
            key = (int(r["frame"]), r["joint"])
            if key not in residual:
                problems.append(f"report: frame {key[0]} joint {key[1]} was not compared")
                continue
            d, t = residual[key]
            says = []
            if r["position_error"] != "" and not abs(float(r["position_error"]) - d) <= a.tol * h:
                says.append(f"posec {float(r['position_error']):.3g} from its position target, here {d:.3g}")
            if r["orientation_error"] != "" and t is not None and \
                    not abs(float(r["orientation_error"]) - t) <= a.angle_tol:
                says.append(f"posec {float(r['orientation_error']):.3g} rad from its orientation, here {t:.3g}")
            if r["reached"] == "1" and (d > a.tol * h or (t is not None and t > a.angle_tol)):
                says.append("reached, says posec")
            if says:
                disagree += 1
                problems.append(f"report: frame {key[0]} {key[1]}: " + "; ".join(says))

    def where(w):
        return f"{w[1][1]}@{w[1][0]}" if w[1] else "-"
    line = (f"frames {len(frames)}, joints {len(compared)}, H {h:.6g}, "
            f"max |dp| {worst_p[0]:.3g} ({where(worst_p)}) = {worst_p[0] / h:.3g} H")
    if want_m:
        line += f", max angle {worst_a[0]:.3g} rad ({where(worst_a)})"
    line += f", {nvalues} DoF values"
    if a.report:
        line += f", report {'agrees' if not disagree else f'disagrees {disagree}x'}"
    print(line)
    for p in problems[:20]:
        print("  " + p)
    if len(problems) > 20:
        print(f"  … and {len(problems) - 20} more")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
