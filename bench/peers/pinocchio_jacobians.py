#!/usr/bin/env python3
"""pinocchio_jacobians.py SKELETON_INFO.json: Pinocchio's computeJointJacobians per frame, and with
every joint's getJointJacobian (LOCAL_WORLD_ALIGNED) after it, on the model of a BVH skeleton.

The model is the one `posec info --json FILE.bvh` describes: the root (6 channels) a free flyer,
every joint with 3 rotation channels a spherical ZYX joint, at the joints' offsets; joints without
channels (end sites) are operational frames. Random configurations, one per call, as posec's
benchmark walks through a clip's frames. Prints nanoseconds per frame, and the cost of the Python
binding call itself (the same calls on a one-joint model), which the figures include.
"""
import json
import sys
import timeit

import numpy as np
import pinocchio as pin


def model_of(info):
    model = pin.Model()
    ids = {}
    for joint in info["joints"]:
        parent = ids[joint["parent"]] if joint["parent"] else 0
        placement = pin.SE3(np.eye(3), np.array(joint["offset"], dtype=float))
        if joint["dof_count"] == 6:
            ids[joint["name"]] = model.addJoint(parent, pin.JointModelFreeFlyer(), placement, joint["name"])
        elif joint["dof_count"] == 3:
            ids[joint["name"]] = model.addJoint(parent, pin.JointModelSphericalZYX(), placement, joint["name"])
        elif joint["dof_count"] == 0:
            ids[joint["name"]] = parent
            model.addFrame(pin.Frame(joint["name"], parent, placement, pin.FrameType.OP_FRAME))
        else:
            sys.exit(f"joint {joint['name']}: {joint['dof_count']} DoFs; this model takes 0, 3 or 6")
    return model


def per_call(function, calls):
    return min(timeit.repeat(function, number=calls, repeat=5)) / calls * 1e9


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    model = model_of(json.load(open(sys.argv[1])))
    data = model.createData()
    rng = np.random.default_rng(1)
    configurations = [pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq)) for _ in range(64)]
    state = {"i": 0}

    def next_q():
        state["i"] = (state["i"] + 1) % len(configurations)
        return configurations[state["i"]]

    def jacobians():
        pin.computeJointJacobians(model, data, next_q())

    def every_joint():
        pin.computeJointJacobians(model, data, next_q())
        for j in range(1, model.njoints):
            pin.getJointJacobian(model, data, j, pin.LOCAL_WORLD_ALIGNED)

    tiny = pin.Model()
    tiny.addJoint(0, pin.JointModelRX(), pin.SE3.Identity(), "a")
    tiny_data = tiny.createData()
    q1 = np.zeros(1)
    call = per_call(lambda: pin.computeJointJacobians(tiny, tiny_data, q1), 20000)
    get = per_call(lambda: pin.getJointJacobian(tiny, tiny_data, 1, pin.LOCAL_WORLD_ALIGNED), 20000)
    del rng
    print(f"pinocchio {pin.__version__}: {model.njoints - 1} joints, nv {model.nv}")
    print(f"computeJointJacobians_ns {per_call(jacobians, 20000):.0f}")
    print(f"every_joint_ns {per_call(every_joint, 2000):.0f}")
    print(f"binding_call_ns {call:.0f}")
    print(f"binding_get_ns {get:.0f}")


if __name__ == "__main__":
    main()
