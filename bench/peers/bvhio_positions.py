#!/usr/bin/env python3
"""bvhio_positions.py IN.bvh OUT.csv: world position of every joint in every frame, computed by bvhio.

bvhio (PyPI bvhio) has no command-line tool, so this is the smallest driver that does the job
`posec convert IN.bvh -o OUT.csv --csv positions` does, with bvhio's own documented calls:
bvhio.readAsHierarchy(path) reads the file into a joint hierarchy (local rest pose and keyframes per
joint), root.loadPose(frame) poses the whole tree at one frame, and joint.PositionWorld is that
joint's world position. Rows are written as posec writes them, one per frame and joint:

    frame,time,joint,x,y,z

bvhio keeps no End Sites as joints, so they are not written (posec writes them as <parent>_end).
Numbers are written with repr (shortest round trip of the float32 values bvhio computes in).
"""
import sys

import bvhio


def main() -> int:
    if len(sys.argv) != 3:
        print("usage: bvhio_positions.py IN.bvh OUT.csv", file=sys.stderr)
        return 2
    src, dst = sys.argv[1], sys.argv[2]
    frame_time = bvhio.readAsBvh(src, loadKeyFrames=False).FrameTime
    root = bvhio.readAsHierarchy(src)
    joints = [joint for joint, _index, _depth in root.layout()]
    start, end = root.getKeyframeRange()
    with open(dst, "w", newline="") as out:
        out.write("frame,time,joint,x,y,z\n")
        for frame in range(start, end + 1):
            root.loadPose(frame)
            time = repr(frame * frame_time)
            rows = []
            for joint in joints:
                p = joint.PositionWorld
                rows.append(f"{frame},{time},{joint.Name},{p.x!r},{p.y!r},{p.z!r}\n")
            out.write("".join(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
