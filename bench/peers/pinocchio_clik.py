#!/usr/bin/env python3
"""pinocchio_clik.py: Pinocchio on the targets of `posec_ik_bench targets`, and the harness's check.

  pinocchio_clik.py check URDF TARGETS.csv
      Pinocchio's FK of every target's joints against the position posec's FK wrote beside them:
      the largest distance (the two chains are the same only if it is ~1e-15 m).
  pinocchio_clik.py solve URDF TARGETS.csv OUT.csv [DT|auto]
      The position-only CLIK loop of Pinocchio's examples (inverse-kinematics-3d.py: the 3 linear
      rows of the frame Jacobian, damped pseudo-inverse, damp 1e-12, eps 1e-6, IT_MAX 1000), from
      the "rest" row, q clipped to the limits after each pin.integrate. DT auto (the default):
      DT 1 and 0.5 tried on the first PILOT targets and the one solving more kept (ties: faster).
  pinocchio_clik.py score URDF TARGETS.csv RESULT.csv
      A result file (index, time_ns, iterations, converged, joints) judged by Pinocchio's FK:
      solved when within the limits and ≤ TOLERANCE (1e-6 m) from the target.
Prints `key value` lines.
"""
import csv
import sys
import time

import numpy as np
import pinocchio as pin

EFFECTOR = "tool"
TOLERANCE = 1e-6
PILOT = 1000
EPS, IT_MAX, DAMP = 1e-6, 1000, 1e-12


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


class Arm:
    def __init__(self, urdf, joint_names):
        self.model = pin.buildModelFromUrdf(urdf)
        self.data = self.model.createData()
        self.frame = self.model.getFrameId(EFFECTOR, pin.FrameType.BODY)  # the link, not its fixed joint (the same place)
        if list(self.model.names)[1:] != joint_names or self.model.nq != len(joint_names):
            sys.exit(f"pinocchio_clik.py: the model's joints {list(self.model.names)[1:]} are not {joint_names}")
        self.lower, self.upper = self.model.lowerPositionLimit, self.model.upperPositionLimit

    def position(self, q):
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.data.oMf[self.frame].translation.copy()

    def clik(self, q, target, dt):
        """The docs' loop, on a frame; returns q, iterations, whether it converged."""
        model, data = self.model, self.data
        desired = pin.SE3(np.eye(3), target)
        for it in range(IT_MAX + 1):
            pin.framesForwardKinematics(model, data, q)
            err = data.oMf[self.frame].actInv(desired).translation
            if np.linalg.norm(err) < EPS:
                return q, it, True
            if it == IT_MAX:
                return q, it, False
            J = -pin.computeFrameJacobian(model, data, q, self.frame)[:3, :]
            v = -J.T.dot(np.linalg.solve(J.dot(J.T) + DAMP * np.eye(3), err))
            q = np.clip(pin.integrate(model, q, v * dt), self.lower, self.upper)
        raise AssertionError("unreachable")


def read_targets(path):
    header, rows = read_rows(path)
    names = [name.split(".")[0] for name in header[1:-3]]
    rest = next(np.array(r[1:-3], dtype=float) for r in rows if r[0] == "rest")
    targets = [(np.array(r[1:-3], dtype=float), np.array(r[-3:], dtype=float)) for r in rows if r[0] != "rest"]
    return names, rest, targets


def check(urdf, targets_path):
    header, rows = read_rows(targets_path)
    arm = Arm(urdf, [name.split(".")[0] for name in header[1:-3]])
    poses = [(np.array(r[1:-3], dtype=float), np.array(r[-3:], dtype=float)) for r in rows]  # the rest row too
    worst = max(np.linalg.norm(arm.position(q) - p) for q, p in poses)
    print(f"pinocchio {pin.__version__}")
    print(f"fk_poses {len(poses)}")
    print(f"fk_max_difference_m {worst:.3g}")


def run(arm, rest, targets, dt, out=None):
    solved, times = 0, []
    for i, (_, target) in enumerate(targets):
        t0 = time.perf_counter_ns()
        q, iterations, converged = arm.clik(rest.copy(), target, dt)
        t1 = time.perf_counter_ns()
        solved += converged
        times.append(t1 - t0)
        if out:
            out.write(f"{i},{t1 - t0},{iterations},{int(converged)}," + ",".join(repr(float(v)) for v in q) + "\n")
    return solved, float(np.median(times))


def solve(urdf, targets_path, out_path, dt_option):
    names, rest, targets = read_targets(targets_path)
    arm = Arm(urdf, names)
    if dt_option == "auto":
        pilot = {dt: run(arm, rest, targets[:PILOT], dt) for dt in (1.0, 0.5)}
        for dt, (solved, median) in pilot.items():
            print(f"pilot_dt_{dt:g} {solved}/{min(PILOT, len(targets))} solved, median {median / 1e3:.0f} us")
        dt = max(pilot, key=lambda d: (pilot[d][0], -pilot[d][1]))
    else:
        dt = float(dt_option)
    with open(out_path, "w") as out:
        out.write("index,time_ns,iterations,converged," + ",".join(names) + "\n")
        run(arm, rest, targets, dt, out)
    print(f"pinocchio {pin.__version__}")
    print(f"dt {dt:g}")
    print(f"solves {len(targets)}")


def score(urdf, targets_path, result_path):
    names, _, targets = read_targets(targets_path)
    arm = Arm(urdf, names)
    header, rows = read_rows(result_path)
    first = next(c for c, name in enumerate(header) if name.split(".")[0] == names[0])  # posec's has an extra column
    times, errors, failed = [], [], []
    for row in rows:
        i = int(row[0])
        q = np.array(row[first:first + len(names)], dtype=float)
        inside = bool(np.all(q >= arm.lower) and np.all(q <= arm.upper))
        error = float(np.linalg.norm(arm.position(q) - targets[i][1])) if inside else float("inf")
        times.append(int(row[1]))
        errors.append(error)
        if not error <= TOLERANCE:
            failed.append(i)
    times = np.array(times, dtype=float)
    print(f"solves {len(rows)}")
    print(f"solved {len(rows) - len(failed)}")
    print(f"median_us {np.median(times) / 1e3:.3f}")
    print(f"p99_us {np.percentile(times, 99) / 1e3:.3f}")
    print(f"max_error_solved_m {max([e for e in errors if e <= TOLERANCE], default=0.0):.3g}")
    print(f"failed {' '.join(map(str, failed)) if failed else '-'}")


def main():
    args = sys.argv[1:]
    if len(args) == 3 and args[0] == "check":
        check(args[1], args[2])
    elif len(args) in (4, 5) and args[0] == "solve":
        solve(args[1], args[2], args[3], args[4] if len(args) == 5 else "auto")
    elif len(args) == 4 and args[0] == "score":
        score(args[1], args[2], args[3])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
