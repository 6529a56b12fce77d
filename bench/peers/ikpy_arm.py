#!/usr/bin/env python3
"""ikpy_arm.py URDF TARGETS.csv OUT.csv: ikpy's inverse_kinematics on each target of
`posec_ik_bench targets` (the "rest" row is every solve's initial_position), position only, the
7 revolute joints active, ikpy's defaults otherwise (its least_squares optimizer and tolerances).

ikpy takes milliseconds a solve, so when the first PILOT solves say that all of them would take
more than IKPY_BUDGET_S seconds (default 300), only the first IKPY_FALLBACK_COUNT (default 1000)
are solved; IKPY_COUNT=N fixes the count instead. The first N targets either way, so a shorter
run is the start of a longer one. OUT: index, time_ns, iterations (ikpy tells none: -1),
converged (-1: the harness decides), then the joints. Prints `key value` lines.
"""
import csv
import os
import sys
import time
import warnings

import ikpy
import ikpy.chain
import numpy as np

PILOT = 50


def read_targets(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, rest = rows[0], None
    names = [name.split(".")[0] for name in header[1:-3]]
    targets = []
    for row in rows[1:]:
        values = np.array(row[1:], dtype=float)
        if row[0] == "rest":
            rest = values[:-3]
        else:
            targets.append(values[-3:])
    return names, rest, targets


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    urdf, targets_path, out_path = sys.argv[1:]
    names, rest, targets = read_targets(targets_path)
    with warnings.catch_warnings():  # the probe, every link active, warns that fixed ones cannot move
        warnings.simplefilter("ignore")
        probe = ikpy.chain.Chain.from_urdf_file(urdf, base_elements=["base"])
    mask = [link.joint_type == "revolute" for link in probe.links]
    chain = ikpy.chain.Chain.from_urdf_file(urdf, base_elements=["base"], active_links_mask=mask)
    active = [link.name for link, on in zip(chain.links, mask) if on]
    if active != names:
        sys.exit(f"ikpy_arm.py: the chain's joints {active} are not the targets' {names}")
    initial = chain.active_to_full(rest, np.zeros(len(chain.links)))

    fixed = os.environ.get("IKPY_COUNT")
    count = min(int(fixed), len(targets)) if fixed else len(targets)
    budget = float(os.environ.get("IKPY_BUDGET_S", "300"))
    reason = "IKPY_COUNT" if fixed else "all"
    with open(out_path, "w") as out:
        out.write("index,time_ns,iterations,converged," + ",".join(names) + "\n")
        started = time.perf_counter()
        i = 0
        while i < count:
            t0 = time.perf_counter_ns()
            solution = chain.inverse_kinematics(target_position=targets[i], initial_position=initial)
            t1 = time.perf_counter_ns()
            q = chain.active_from_full(solution)
            out.write(f"{i},{t1 - t0},-1,-1," + ",".join(repr(float(v)) for v in q) + "\n")
            i += 1
            if i == PILOT and not fixed:
                estimate = (time.perf_counter() - started) / PILOT * len(targets)
                if estimate > budget:
                    count = min(int(os.environ.get("IKPY_FALLBACK_COUNT", "1000")), len(targets))
                    reason = f"{len(targets)} solves estimated at {estimate:.0f} s > IKPY_BUDGET_S={budget:.0f}"
    print(f"ikpy {ikpy.__version__}")
    print(f"solves {count}")
    print(f"count_reason {reason}")


if __name__ == "__main__":
    main()
