#!/usr/bin/env python3
"""oracle.pinocchio: posec's Jacobians against Pinocchio's on chains Pinocchio can express.

Random chains of a free flyer root (posec: a free joint with a quaternion), revolute joints about
any axis, prismatic joints along any axis and spherical ZYX joints (posec: a ball joint, rotation
"xyz", whose matrix is Rz·Ry·Rx), with random offsets, at random configurations. For every joint,
`posec jacobian --quaternions increment` at the joint's origin and at a point of its frame is
compared with pinocchio.computeFrameJacobian(..., LOCAL_WORLD_ALIGNED) within 1e-9 of the
Jacobian's scale. The free flyer's columns differ by a change of basis only: Pinocchio's are the
body velocity (v, ω) of the root's frame, posec's the world translation and a rotation increment in
the world axes; J_pinocchio = J_posec · R for both halves (R: the root's rotation).

usage: pinocchio_jacobian.py POSEC
"""
import csv
import io
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pinocchio as pin

TOLERANCE = 1e-9
CHAINS = 6
CONFIGURATIONS = 5


def unit(v):
    return v / np.linalg.norm(v)


def random_chain(rng, length):
    """Joint kinds and parameters, each joint the child of the one before."""
    chain = [("free", None, np.zeros(3))]
    for _ in range(length):
        kind = rng.choice(["revolute", "prismatic", "spherical"])
        axis = unit(rng.normal(size=3)) if kind != "spherical" else None
        chain.append((kind, axis, rng.uniform(-1.0, 1.0, size=3)))
    return chain


def pinocchio_model(chain, point):
    model = pin.Model()
    parent = 0
    for index, (kind, axis, offset) in enumerate(chain):
        if kind == "free":
            joint = pin.JointModelFreeFlyer()
        elif kind == "revolute":
            joint = pin.JointModelRevoluteUnaligned(axis)
        elif kind == "prismatic":
            joint = pin.JointModelPrismaticUnaligned(axis)
        else:
            joint = pin.JointModelSphericalZYX()
        parent = model.addJoint(parent, joint, pin.SE3(np.eye(3), offset), f"j{index}")
        model.addFrame(pin.Frame(f"p{index}", parent, pin.SE3(np.eye(3), point), pin.FrameType.OP_FRAME))
    return model


def posec_skeleton(chain):
    joints = []
    for index, (kind, axis, offset) in enumerate(chain):
        joint = {"name": f"j{index}", "offset": list(offset)}
        if index > 0:
            joint["parent"] = f"j{index - 1}"
        if kind == "free":
            joint.update(type="free", rotation="quaternion")
        elif kind == "revolute":
            joint.update(type="hinge", axis=list(axis))
        elif kind == "prismatic":
            joint.update(type="prismatic", axis=list(axis))
        else:
            joint.update(type="ball", rotation="xyz")
        joints.append(joint)
    return {"format": "posec-skeleton", "version": 1, "units": {"length": "m", "angle": "rad"}, "joints": joints}


def posec_pose(chain, q):
    """Pinocchio's configuration as posec's Φ: the same numbers, a spherical joint's (z, y, x)
    angles as posec's rx, ry, rz."""
    phi = list(q[0:7])  # x, y, z, qx, qy, qz, qw both
    cursor = 7
    for kind, _, _ in chain[1:]:
        if kind == "spherical":
            z, y, x = q[cursor:cursor + 3]
            phi += [x, y, z]
            cursor += 3
        else:
            phi.append(q[cursor])
            cursor += 1
    return phi


def posec_columns_to_pinocchio(chain, jacobian, rotation):
    """posec's columns (per DoF in Φ order, the root's as translation then increment) as
    Pinocchio's v order: the root's body velocity, then each joint's in its own order."""
    out = np.zeros((6, jacobian.shape[1]))
    out[:, 0:3] = jacobian[:, 0:3] @ rotation
    out[:, 3:6] = jacobian[:, 3:6] @ rotation
    cursor = 6
    for kind, _, _ in chain[1:]:
        if kind == "spherical":
            out[:, cursor:cursor + 3] = jacobian[:, [cursor + 2, cursor + 1, cursor]]
            cursor += 3
        else:
            out[:, cursor] = jacobian[:, cursor]
            cursor += 1
    return out


def run_posec(posec, skeleton, poses, joint, point):
    result = subprocess.run(
        [posec, "jacobian", skeleton, poses, "--joint", joint, "--quaternions", "increment",
         "--point", ",".join(repr(float(c)) for c in point), "--limits", "ignore"],
        capture_output=True, text=True, check=False)
    if result.returncode != 0:
        sys.exit(f"posec jacobian failed: {result.stderr}")
    rows = list(csv.reader(io.StringIO(result.stdout)))[1:]
    frames = {}
    for row in rows:
        frames.setdefault(int(row[0]), []).append([float(v) for v in row[3:]])
    return [np.array(frames[f]) for f in sorted(frames)]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    posec = sys.argv[1]
    rng = np.random.default_rng(18)
    worst = 0.0
    compared = 0
    with tempfile.TemporaryDirectory(prefix="posec-pinocchio.") as work:
        for c in range(CHAINS):
            chain = random_chain(rng, 3 + c)
            point = rng.uniform(-0.5, 0.5, size=3)
            model = pinocchio_model(chain, point)
            data = model.createData()
            configurations = [pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
                              for _ in range(CONFIGURATIONS)]
            skeleton = Path(work) / f"chain{c}.skeleton.json"
            skeleton.write_text(json.dumps(posec_skeleton(chain)))
            poses = Path(work) / f"chain{c}.pose.csv"
            names = [d for j in posec_skeleton_dofs(chain) for d in j]
            poses.write_text(",".join(names) + "\n" +
                             "".join(",".join(repr(float(v)) for v in posec_pose(chain, q)) + "\n"
                                     for q in configurations))
            for index in range(len(chain)):
                for at in (np.zeros(3), point):
                    got = run_posec(posec, str(skeleton), str(poses), f"j{index}", at)
                    frame_name = f"p{index}" if at is point else None
                    for f, q in enumerate(configurations):
                        pin.forwardKinematics(model, data, q)
                        pin.updateFramePlacements(model, data)
                        if frame_name is None:
                            pin.computeJointJacobians(model, data, q)
                            expected = pin.getJointJacobian(model, data, index + 1, pin.LOCAL_WORLD_ALIGNED)
                        else:
                            expected = pin.computeFrameJacobian(model, data, q, model.getFrameId(frame_name),
                                                                pin.LOCAL_WORLD_ALIGNED)
                        rotation = data.oMi[1].rotation
                        mapped = posec_columns_to_pinocchio(chain, got[f], rotation)
                        scale = max(1.0, float(np.abs(expected).max()))
                        error = float(np.abs(mapped - expected).max()) / scale
                        worst = max(worst, error)
                        compared += 1
                        if error > TOLERANCE:
                            sys.exit(f"chain {c} joint j{index} frame {f} point {at}: posec and Pinocchio differ by "
                                     f"{error:.3g}\nposec (as Pinocchio's columns):\n{mapped}\npinocchio:\n{expected}")
    print(f"oracle.pinocchio: {compared} Jacobians of {CHAINS} chains agree with Pinocchio {pin.__version__} "
          f"within {worst:.2g} (tolerance {TOLERANCE:g})")


def posec_skeleton_dofs(chain):
    """posec's DoF names, joint by joint, in Φ order."""
    names = []
    for index, (kind, _, _) in enumerate(chain):
        j = f"j{index}"
        if kind == "free":
            names.append([f"{j}.{d}" for d in ("tx", "ty", "tz", "qx", "qy", "qz", "qw")])
        elif kind == "revolute":
            names.append([f"{j}.angle"])
        elif kind == "prismatic":
            names.append([f"{j}.t"])
        else:
            names.append([f"{j}.{d}" for d in ("rx", "ry", "rz")])
    return names


if __name__ == "__main__":
    main()
