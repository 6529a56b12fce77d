#!/usr/bin/env python3
"""Closed-form forward-kinematics oracle for posec.

An independent implementation of posec's skeleton and pose formats
(docs/formats.md) and of the closed-form joint matrices of issue 2, written
without reference to the C++ sources.  It produces the expected world-matrix
CSV files under tests/expected/ that the CLI tests compare against.

Standard library only (no numpy).

Usage:
    closed_form_fk.py SKELETON.json [POSE.json|POSE.csv] [--positions] [--fps N]
    closed_form_fk.py --self-test

Without a pose file it writes one frame at the rest pose.  --fps is only used
for a CSV pose file that has no `time` column (default 30), as posec does.

What it deliberately does NOT do: limit clamping.  Any value outside its DoF's
[min, max] aborts (exit 2), so a sample that would be clamped is caught.

Conventions (see docs/formats.md):
  * L = T(r) . C1 . ... . Cn, W = W_parent . L, a root's W = L.
  * Angles are read in the skeleton's units.angle (default deg) or, for a pose
    JSON, its own units.angle; they are converted to radians once, when read.
  * Numbers are written with the shortest round-trip digits (those of Python's
    repr()), laid out the way C++ std::to_chars(double) lays them out
    (shorter of fixed / scientific, fixed on a tie): "1", not "1.0";
    "6.123233995736766e-17"; -0 is written "0".
"""

import argparse
import csv
import difflib
import json
import math
import sys

PROG = "closed_form_fk"


class OracleError(Exception):
    pass


def fail(msg):
    raise OracleError(msg)


def warn(msg):
    print(f"{PROG}: warning: {msg}", file=sys.stderr)


# --------------------------------------------------------------------------
# 3x3 and 4x4 matrices as lists of rows
# --------------------------------------------------------------------------

I3 = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def mul3(a, b):
    return [[a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j]
             for j in range(3)] for i in range(3)]


def mul4(a, b):
    return [[a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j] + a[i][3] * b[3][j]
             for j in range(4)] for i in range(4)]


def affine(m3, t):
    """The 4x4 matrix [[m3, t], [0 0 0 1]]."""
    return [[float(m3[0][0]), float(m3[0][1]), float(m3[0][2]), float(t[0])],
            [float(m3[1][0]), float(m3[1][1]), float(m3[1][2]), float(t[1])],
            [float(m3[2][0]), float(m3[2][1]), float(m3[2][2]), float(t[2])],
            [0.0, 0.0, 0.0, 1.0]]


def add3(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def scaled3(k, v):
    return (k * v[0], k * v[1], k * v[2])


# --------------------------------------------------------------------------
# closed-form rotation matrices (issue 2)
# --------------------------------------------------------------------------

def rot_x(t):
    c, s = math.cos(t), math.sin(t)
    return [[1.0, 0.0, 0.0],
            [0.0, c, -s],
            [0.0, s, c]]


def rot_y(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, 0.0, s],
            [0.0, 1.0, 0.0],
            [-s, 0.0, c]]


def rot_z(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, -s, 0.0],
            [s, c, 0.0],
            [0.0, 0.0, 1.0]]


ELEMENTARY = {"x": rot_x, "y": rot_y, "z": rot_z}


def rodrigues(a, t):
    """Rotation by t about the unit axis a, exactly as issue 2 writes it:
    diagonal a_i^2 + c(1 - a_i^2); off-diagonal a_i a_j (1-c) -/+ a_k s with
    the upper sign above the diagonal."""
    ax, ay, az = a
    c, s = math.cos(t), math.sin(t)
    k = 1.0 - c
    return [[ax * ax + c * (1.0 - ax * ax), ax * ay * k - az * s, ax * az * k + ay * s],
            [ax * ay * k + az * s, ay * ay + c * (1.0 - ay * ay), ay * az * k - ax * s],
            [ax * az * k - ay * s, ay * az * k + ax * s, az * az + c * (1.0 - az * az)]]


def rot_axis(axis, t):
    """axis is (letter or None, unit vector)."""
    letter, vec = axis
    if letter is not None:
        return ELEMENTARY[letter](t)
    return rodrigues(vec, t)


def universal_matrix(axes, t1, t2):
    """First axis applied first, in the parent's frame: R = R_second . R_first."""
    if axes == "xy":
        # explicit closed form of Ry(ty) . Rx(tx) from issue 2
        cx, sx = math.cos(t1), math.sin(t1)
        cy, sy = math.cos(t2), math.sin(t2)
        return [[cy, sx * sy, cx * sy],
                [0.0, cx, -sx],
                [-sy, sx * cy, cx * cy]]
    return mul3(ELEMENTARY[axes[1]](t2), ELEMENTARY[axes[0]](t1))


def euler_matrix(order, angles):
    """Rotations applied in the letters' order: "xyz" -> Rz . Ry . Rx.
    angles maps letter -> radians."""
    if order == "xyz":
        cx, sx = math.cos(angles["x"]), math.sin(angles["x"])
        cy, sy = math.cos(angles["y"]), math.sin(angles["y"])
        cz, sz = math.cos(angles["z"]), math.sin(angles["z"])
        return [[cy * cz, sx * sy * cz - cx * sz, cx * sy * cz + sx * sz],
                [cy * sz, sx * sy * sz + cx * cz, cx * sy * sz - sx * cz],
                [-sy, sx * cy, cx * cy]]
    first, second, third = order
    return mul3(ELEMENTARY[third](angles[third]),
                mul3(ELEMENTARY[second](angles[second]), ELEMENTARY[first](angles[first])))


def quat_matrix(qx, qy, qz, qw):
    n = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    if n == 0.0:
        fail("zero quaternion")
    x, y, z, w = qx / n, qy / n, qz / n, qw / n
    return [[1 - 2 * y * y - 2 * z * z, 2 * x * y - 2 * w * z, 2 * x * z + 2 * w * y],
            [2 * x * y + 2 * w * z, 1 - 2 * x * x - 2 * z * z, 2 * y * z - 2 * w * x],
            [2 * x * z - 2 * w * y, 2 * y * z + 2 * w * x, 1 - 2 * x * x - 2 * y * y]]


def axis_scale_matrix(axis, s):
    """Scale by s along a, 1 across: I + (s-1) a a^T (diag for a letter axis)."""
    letter, a = axis
    if letter is not None:
        d = [1.0, 1.0, 1.0]
        d["xyz".index(letter)] = s
        return [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]]
    k = s - 1.0
    return [[(1.0 if i == j else 0.0) + k * a[i] * a[j] for j in range(3)] for i in range(3)]


def volume_matrix(axis, s):
    """s^(-1/2) I + (s - s^(-1/2)) a a^T: s along a, 1/sqrt(s) across."""
    if not s > 0:
        fail(f"volume scale must be > 0, got {s!r}")
    letter, a = axis
    q = 1.0 / math.sqrt(s)
    if letter is not None:
        d = [q, q, q]
        d["xyz".index(letter)] = s
        return [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]]
    k = s - q
    return [[(q if i == j else 0.0) + k * a[i] * a[j] for j in range(3)] for i in range(3)]


def shear_matrix(terms):
    """terms: list of (i, j, k); identity with entry (i, j) = k."""
    h = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    for i, j, k in terms:
        h[i][j] = k
    return h


# --------------------------------------------------------------------------
# number output: shortest round-trip digits, std::to_chars layout
# --------------------------------------------------------------------------

def fmt(x):
    x = float(x)
    if math.isnan(x) or math.isinf(x):
        fail(f"non-finite result {x!r}")
    if x == 0.0:
        return "0"  # also for -0.0
    sign = "-" if x < 0 else ""
    r = repr(abs(x))
    if "e" in r:
        mant, exp = r.split("e")
        exp = int(exp)
    else:
        mant, exp = r, 0
    if "." in mant:
        ip, fp = mant.split(".")
    else:
        ip, fp = mant, ""
    digits = ip + fp
    point = len(ip) + exp          # value = 0.<digits> * 10^point
    stripped = digits.lstrip("0")
    point -= len(digits) - len(stripped)
    digits = stripped.rstrip("0")
    n = len(digits)
    if point <= 0:
        fixed = "0." + "0" * (-point) + digits
    elif point >= n:
        fixed = str(int(abs(x)))   # an integer: to_chars prints its exact digits
    else:
        fixed = digits[:point] + "." + digits[point:]
    e = point - 1
    sci = digits[0] + ("." + digits[1:] if n > 1 else "") + \
        "e" + ("-" if e < 0 else "+") + f"{abs(e):02d}"
    return sign + (fixed if len(fixed) <= len(sci) else sci)


# --------------------------------------------------------------------------
# skeleton
# --------------------------------------------------------------------------

ANGLE, LENGTH, SCALE, SHEAR, QUAT = "angle", "length", "scale", "shear", "quaternion"
EULER_ORDERS = ("xyz", "xzy", "yxz", "yzx", "zxy", "zyx")
COMMON_KEYS = {"name", "parent", "type", "offset", "rest", "limits", "box"}
TYPE_KEYS = {
    "fixed": set(), "hinge": {"axis"}, "universal": {"axes"}, "ball": {"rotation"},
    "prismatic": {"axis"}, "translation": set(), "free": {"rotation"},
    "screw": {"axis", "pitch"}, "planar": {"plane"}, "scale": {"axis"},
    "scale3": set(), "volume": {"axis"}, "shear": {"terms"}, "custom": {"channels"},
}
PLANES = {"xy": ("tx", "ty", "rz"), "yz": ("ty", "tz", "rx"), "zx": ("tz", "tx", "ry")}
UNIT = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def num(v, where):
    if not is_number(v) or not math.isfinite(v):
        fail(f"{where}: expected a finite number, got {v!r}")
    return float(v)


def vec3(v, where):
    if not isinstance(v, list) or len(v) != 3:
        fail(f"{where}: expected [x, y, z], got {v!r}")
    return tuple(num(c, f"{where}/{i}") for i, c in enumerate(v))


def parse_axis(v, where):
    if isinstance(v, str):
        if v not in UNIT:
            fail(f"{where}: axis must be x, y, z or a vector, got {v!r}")
        return (v, UNIT[v])
    a = vec3(v, where)
    n = math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
    if n == 0.0:
        fail(f"{where}: zero axis")
    return (None, (a[0] / n, a[1] / n, a[2] / n))


class Joint:
    def __init__(self):
        self.name = None
        self.parent = None        # index or None
        self.offset = (0.0, 0.0, 0.0)
        self.dofs = []            # [(dof name, kind)] in Phi order
        self.quats = []           # [(x, y, z, w) dof names] normalised as groups
        self.rest = {}            # dof -> internal value
        self.limits = {}          # dof -> (min, max) internal
        self.local = None         # function(values dict) -> 4x4


def default_rest(kind, dof_name, quat_w_names):
    if kind == SCALE:
        return 1.0
    if kind == QUAT:
        return 1.0 if dof_name in quat_w_names else 0.0
    return 0.0


class Skeleton:
    def __init__(self, path):
        self.path = path
        try:
            with open(path, "r", encoding="utf-8") as f:
                doc = json.load(f, parse_constant=self._bad_constant)
        except json.JSONDecodeError as e:
            fail(f"{path}:{e.lineno}:{e.colno}: syntax error: {e.msg}")
        if not isinstance(doc, dict):
            fail(f"{path}: top level must be an object")
        extra = set(doc) - {"format", "version", "name", "units", "joints"}
        if extra:
            fail(f"{path}: unknown key(s) {sorted(extra)}")
        if doc.get("format") != "posec-skeleton":
            fail(f"{path}: /format must be \"posec-skeleton\"")
        if doc.get("version") != 1:
            fail(f"{path}: /version must be 1")
        units = doc.get("units", {})
        if set(units) - {"length", "angle"}:
            fail(f"{path}: /units: unknown key(s)")
        self.length_unit = units.get("length", "m")
        if self.length_unit not in ("m", "cm", "mm", "in", "ft"):
            fail(f"{path}: /units/length: {self.length_unit!r}")
        self.angle_unit = units.get("angle", "deg")
        if self.angle_unit not in ("deg", "rad"):
            fail(f"{path}: /units/angle: {self.angle_unit!r}")
        joints = doc.get("joints")
        if not isinstance(joints, list) or not joints:
            fail(f"{path}: /joints must be a non-empty array")
        self.joints = []
        self.index = {}
        for i, jd in enumerate(joints):
            self.joints.append(self._joint(jd, f"{path}: /joints/{i}"))
            self.index[self.joints[-1].name] = i
        self.phi = [(j.name + "." + d, ji, d, kind)
                    for ji, j in enumerate(self.joints) for d, kind in j.dofs]
        self.phi_index = {full: k for k, (full, _, _, _) in enumerate(self.phi)}

    @staticmethod
    def _bad_constant(name):
        fail(f"non-finite number {name} in JSON")

    def angle_to_rad(self, v, unit=None):
        unit = unit or self.angle_unit
        return math.radians(v) if unit == "deg" else v

    def _joint(self, jd, where):
        if not isinstance(jd, dict):
            fail(f"{where}: a joint must be an object")
        j = Joint()
        j.name = jd.get("name")
        if not isinstance(j.name, str) or not j.name:
            fail(f"{where}/name: a non-empty string is required")
        if j.name in self.index:
            fail(f"{where}/name: duplicate joint name {j.name!r}")
        if "parent" in jd:
            if jd["parent"] not in self.index:
                fail(f"{where}/parent: {jd['parent']!r} is not a joint declared earlier")
            j.parent = self.index[jd["parent"]]
        jtype = jd.get("type")
        if jtype not in TYPE_KEYS:
            fail(f"{where}/type: unknown joint type {jtype!r}")
        extra = set(jd) - COMMON_KEYS - TYPE_KEYS[jtype]
        if extra:
            fail(f"{where}: key(s) {sorted(extra)} not used by a {jtype} joint")
        for k in TYPE_KEYS[jtype]:
            if k not in jd:
                fail(f"{where}: a {jtype} joint needs \"{k}\"")
        if "offset" in jd:
            j.offset = vec3(jd["offset"], f"{where}/offset")
        self._build(j, jtype, jd, where)

        names = [d for d, _ in j.dofs]
        if len(set(names)) != len(names):
            fail(f"{where}: DoF names are not unique: {names}")
        kinds = dict(j.dofs)
        w_names = {q[3] for q in j.quats}
        for d, kind in j.dofs:
            j.rest[d] = default_rest(kind, d, w_names)
        for d, v in jd.get("rest", {}).items():
            if d not in kinds:
                fail(f"{where}/rest/{d}: joint {j.name!r} has no DoF {d!r}")
            v = num(v, f"{where}/rest/{d}")
            j.rest[d] = self.angle_to_rad(v) if kinds[d] == ANGLE else v
        for d, mm in jd.get("limits", {}).items():
            if d not in kinds:
                fail(f"{where}/limits/{d}: joint {j.name!r} has no DoF {d!r}")
            if not isinstance(mm, list) or len(mm) != 2:
                fail(f"{where}/limits/{d}: expected [min, max]")
            lo, hi = num(mm[0], f"{where}/limits/{d}/0"), num(mm[1], f"{where}/limits/{d}/1")
            if lo > hi:
                fail(f"{where}/limits/{d}: min > max")
            if kinds[d] == ANGLE:
                lo, hi = self.angle_to_rad(lo), self.angle_to_rad(hi)
            j.limits[d] = (lo, hi)
            if not lo <= j.rest[d] <= hi:
                fail(f"{where}/rest/{d}: rest value outside the limits")
        for q in j.quats:
            if all(j.rest[c] == 0.0 for c in q):
                fail(f"{where}/rest: zero quaternion")
        if jtype == "volume" and not j.rest["s"] > 0:
            fail(f"{where}/rest/s: volume scale must be > 0")
        if "box" in jd:
            b = jd["box"]
            if not isinstance(b, dict) or set(b) != {"min", "max"}:
                fail(f"{where}/box: expected {{\"min\": [...], \"max\": [...]}}")
            vec3(b["min"], f"{where}/box/min")
            vec3(b["max"], f"{where}/box/max")
        return j

    def _rotation_dofs(self, rot, where):
        """DoFs and matrix builder of a ball/free "rotation"."""
        if rot == "quaternion":
            names = ("qx", "qy", "qz", "qw")
            return ([(n, QUAT) for n in names], [names],
                    lambda v: quat_matrix(v["qx"], v["qy"], v["qz"], v["qw"]))
        if rot not in EULER_ORDERS:
            fail(f"{where}/rotation: {rot!r} is not an Euler order or \"quaternion\"")
        dofs = [("r" + c, ANGLE) for c in rot]
        return dofs, [], lambda v: euler_matrix(rot, {c: v["r" + c] for c in rot})

    def _build(self, j, jtype, jd, where):
        r = j.offset
        if jtype == "fixed":
            j.local = lambda v: affine(I3, r)
        elif jtype == "hinge":
            axis = parse_axis(jd["axis"], f"{where}/axis")
            j.dofs = [("angle", ANGLE)]
            j.local = lambda v: affine(rot_axis(axis, v["angle"]), r)
        elif jtype == "universal":
            axes = jd["axes"]
            if not (isinstance(axes, str) and len(axes) == 2 and set(axes) <= set("xyz")
                    and axes[0] != axes[1]):
                fail(f"{where}/axes: two distinct letters of x, y, z expected")
            d1, d2 = "r" + axes[0], "r" + axes[1]
            j.dofs = [(d1, ANGLE), (d2, ANGLE)]
            j.local = lambda v: affine(universal_matrix(axes, v[d1], v[d2]), r)
        elif jtype == "ball":
            dofs, quats, rot = self._rotation_dofs(jd["rotation"], where)
            j.dofs, j.quats = dofs, quats
            j.local = lambda v: affine(rot(v), r)
        elif jtype == "prismatic":
            axis = parse_axis(jd["axis"], f"{where}/axis")
            j.dofs = [("t", LENGTH)]
            j.local = lambda v: affine(I3, add3(r, scaled3(v["t"], axis[1])))
        elif jtype == "translation":
            j.dofs = [("tx", LENGTH), ("ty", LENGTH), ("tz", LENGTH)]
            j.local = lambda v: affine(I3, add3(r, (v["tx"], v["ty"], v["tz"])))
        elif jtype == "free":
            dofs, quats, rot = self._rotation_dofs(jd["rotation"], where)
            j.dofs = [("tx", LENGTH), ("ty", LENGTH), ("tz", LENGTH)] + dofs
            j.quats = quats
            j.local = lambda v: affine(rot(v), add3(r, (v["tx"], v["ty"], v["tz"])))
        elif jtype == "screw":
            axis = parse_axis(jd["axis"], f"{where}/axis")
            pitch = num(jd["pitch"], f"{where}/pitch")
            j.dofs = [("angle", ANGLE)]
            # pitch per full turn: advance pitch * angle / (2 pi) with the angle in radians
            j.local = lambda v: affine(rot_axis(axis, v["angle"]),
                                       add3(r, scaled3(pitch * v["angle"] / (2.0 * math.pi),
                                                       axis[1])))
        elif jtype == "planar":
            plane = jd["plane"]
            if plane not in PLANES:
                fail(f"{where}/plane: one of xy, yz, zx expected")
            t1, t2, rn = PLANES[plane]
            j.dofs = [(t1, LENGTH), (t2, LENGTH), (rn, ANGLE)]
            e1, e2 = UNIT[t1[1]], UNIT[t2[1]]
            normal = rn[1]

            def planar(v):
                t = add3(add3(r, scaled3(v[t1], e1)), scaled3(v[t2], e2))
                return affine(ELEMENTARY[normal](v[rn]), t)
            j.local = planar
        elif jtype == "scale":
            axis = parse_axis(jd["axis"], f"{where}/axis")
            j.dofs = [("s", SCALE)]
            j.local = lambda v: affine(axis_scale_matrix(axis, v["s"]), r)
        elif jtype == "scale3":
            j.dofs = [("sx", SCALE), ("sy", SCALE), ("sz", SCALE)]
            j.local = lambda v: affine([[v["sx"], 0.0, 0.0], [0.0, v["sy"], 0.0],
                                        [0.0, 0.0, v["sz"]]], r)
        elif jtype == "volume":
            axis = parse_axis(jd["axis"], f"{where}/axis")
            j.dofs = [("s", SCALE)]
            j.local = lambda v: affine(volume_matrix(axis, v["s"]), r)
        elif jtype == "shear":
            terms = jd["terms"]
            if not isinstance(terms, list) or not terms:
                fail(f"{where}/terms: a non-empty list expected")
            parsed = [self._shear_term(t, f"{where}/terms/{i}") for i, t in enumerate(terms)]
            if len(set(terms)) != len(terms):
                fail(f"{where}/terms: terms must be distinct")
            j.dofs = [(t, SHEAR) for t in terms]
            j.local = lambda v: affine(
                shear_matrix([(i, jj, v[t]) for t, (i, jj) in zip(terms, parsed)]), r)
        elif jtype == "custom":
            chans = jd["channels"]
            if not isinstance(chans, list) or not chans:
                fail(f"{where}/channels: a non-empty list expected")
            builders = []
            for ci, ch in enumerate(chans):
                dofs, quats, build = self._channel(ch, f"{where}/channels/{ci}")
                j.dofs += dofs
                j.quats += quats
                builders.append(build)

            def custom(v):
                m = affine(I3, r)
                for b in builders:
                    m = mul4(m, b(v))
                return m
            j.local = custom

    @staticmethod
    def _shear_term(t, where):
        if not (isinstance(t, str) and len(t) == 2 and set(t) <= set("xyz") and t[0] != t[1]):
            fail(f"{where}: a shear term is two distinct letters of x, y, z")
        return ("xyz".index(t[0]), "xyz".index(t[1]))

    def _channel(self, ch, where):
        """-> (dofs, quaternion groups, function(values) -> 4x4)."""
        if isinstance(ch, str):
            if len(ch) != 2 or ch[0] not in "trs" or ch[1] not in "xyz":
                fail(f"{where}: unknown channel {ch!r}")
            op, letter = ch[0], ch[1]
            axis = (letter, UNIT[letter])
            if op == "t":
                return [(ch, LENGTH)], [], lambda v: affine(I3, scaled3(v[ch], axis[1]))
            if op == "r":
                return [(ch, ANGLE)], [], lambda v: affine(rot_axis(axis, v[ch]), (0, 0, 0))
            return [(ch, SCALE)], [], lambda v: affine(axis_scale_matrix(axis, v[ch]), (0, 0, 0))
        if not isinstance(ch, dict):
            fail(f"{where}: a channel is a string or an object")
        if set(ch) - {"op", "axis", "name", "value"}:
            fail(f"{where}: unknown key(s) {sorted(set(ch) - {'op', 'axis', 'name', 'value'})}")
        op = ch.get("op")
        if op not in ("translate", "rotate", "scale", "shear", "quaternion"):
            fail(f"{where}/op: unknown op {op!r}")
        if ("name" in ch) == ("value" in ch):
            fail(f"{where}: exactly one of \"name\" and \"value\"")
        name = ch.get("name")
        if name is not None and (not isinstance(name, str) or not name):
            fail(f"{where}/name: a non-empty string expected")
        if op == "quaternion":
            if "axis" in ch:
                fail(f"{where}/axis: not used by a quaternion channel")
            if name is not None:
                # "name" is a prefix: "q" -> qx, qy, qz, qw
                names = tuple(name + c for c in "xyzw")
                return ([(n, QUAT) for n in names], [names],
                        lambda v: affine(quat_matrix(*(v[n] for n in names)), (0, 0, 0)))
            val = ch["value"]
            if not isinstance(val, list) or len(val) != 4:
                fail(f"{where}/value: [x, y, z, w] expected")
            q = [num(c, f"{where}/value/{i}") for i, c in enumerate(val)]
            n = math.sqrt(sum(c * c for c in q))
            if n == 0.0:
                fail(f"{where}/value: zero quaternion")
            q = [c / n for c in q]
            m = affine(quat_matrix(*q), (0, 0, 0))
            return [], [], lambda v: m
        if "axis" not in ch:
            fail(f"{where}: a {op} channel needs \"axis\"")
        if op == "shear":
            i, jj = self._shear_term(ch["axis"], f"{where}/axis")
            mk = lambda k: affine(shear_matrix([(i, jj, k)]), (0, 0, 0))
            kind = SHEAR
        else:
            axis = parse_axis(ch["axis"], f"{where}/axis")
            if op == "translate":
                mk = lambda t: affine(I3, scaled3(t, axis[1]))
                kind = LENGTH
            elif op == "rotate":
                mk = lambda a: affine(rot_axis(axis, a), (0, 0, 0))
                kind = ANGLE
            else:
                mk = lambda s: affine(axis_scale_matrix(axis, s), (0, 0, 0))
                kind = SCALE
        if name is not None:
            return [(name, kind)], [], lambda v: mk(v[name])
        c = num(ch["value"], f"{where}/value")
        if kind == ANGLE:
            c = self.angle_to_rad(c)
        m = mk(c)
        return [], [], lambda v: m

    # ---- evaluation -------------------------------------------------------

    def rest_frame(self):
        return [self.joints[ji].rest[d] for _, ji, d, _ in self.phi]

    def world(self, phi):
        """phi: list of internal values in Phi order -> list of 4x4 W per joint."""
        values = [dict() for _ in self.joints]
        for (_, ji, d, _), x in zip(self.phi, phi):
            values[ji][d] = x
        ws = []
        for ji, j in enumerate(self.joints):
            loc = j.local(values[ji])
            ws.append(loc if j.parent is None else mul4(ws[j.parent], loc))
        return ws


# --------------------------------------------------------------------------
# pose files
# --------------------------------------------------------------------------

class Clip:
    def __init__(self, frames, fps):
        self.frames = frames   # list of Phi lists (internal units)
        self.fps = fps


def suggest(name, names):
    close = difflib.get_close_matches(name, names, n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def finish_frames(skel, path, partial_frames):
    """partial_frames: list of {phi index: internal value}.  Fill rest values,
    check quaternions, volume and limits."""
    frames = []
    warned = False
    for fi, given in enumerate(partial_frames):
        phi = skel.rest_frame()
        for k, x in given.items():
            phi[k] = x
        for ji, j in enumerate(skel.joints):
            for q in j.quats:
                comps = [phi[skel.phi_index[j.name + "." + c]] for c in q]
                n = math.sqrt(sum(c * c for c in comps))
                if n == 0.0:
                    fail(f"{path}: frame {fi}: zero quaternion {j.name}.{q}")
                if abs(n - 1.0) > 1e-3 and not warned:
                    warn(f"{path}: frame {fi}: quaternion of {j.name!r} has length {n!r}; "
                         "normalised")
                    warned = True
        bad = []
        for k, (full, ji, d, kind) in enumerate(skel.phi):
            j = skel.joints[ji]
            if d in j.limits:
                lo, hi = j.limits[d]
                if not lo <= phi[k] <= hi:
                    if kind == ANGLE and skel.angle_unit == "deg":
                        bad.append(f"{full}={math.degrees(phi[k]):.12g} not in "
                                   f"[{math.degrees(lo):.12g}, {math.degrees(hi):.12g}] (deg)")
                    else:
                        bad.append(f"{full}={phi[k]!r} not in [{lo!r}, {hi!r}]")
        if bad:
            fail(f"{path}: frame {fi}: value(s) outside the limits "
                 f"(this oracle does not clamp): " + "; ".join(bad))
        frames.append(phi)
    # a volume scale <= 0 is caught when its matrix is built (volume_matrix)
    return frames


def read_pose_json(skel, path):
    try:
        with open(path, "r", encoding="utf-8") as f:
            doc = json.load(f, parse_constant=Skeleton._bad_constant)
    except json.JSONDecodeError as e:
        fail(f"{path}:{e.lineno}:{e.colno}: syntax error: {e.msg}")
    if not isinstance(doc, dict):
        fail(f"{path}: top level must be an object")
    extra = set(doc) - {"format", "version", "fps", "units", "dofs", "frames"}
    if extra:
        fail(f"{path}: unknown key(s) {sorted(extra)}")
    if doc.get("format") != "posec-pose" or doc.get("version") != 1:
        fail(f"{path}: not a posec-pose version 1 file")
    fps = doc.get("fps", 30)
    if not is_number(fps) or not fps > 0:
        fail(f"{path}: /fps must be > 0")
    units = doc.get("units", {})
    if set(units) - {"angle", "length"}:
        fail(f"{path}: /units: unknown key(s)")
    angle_unit = units.get("angle", skel.angle_unit)
    if angle_unit not in ("deg", "rad"):
        fail(f"{path}: /units/angle: {angle_unit!r}")
    if "length" in units and units["length"] != skel.length_unit:
        fail(f"{path}: /units/length: {units['length']!r} does not match the skeleton's "
             f"{skel.length_unit!r}")
    rows = doc.get("frames")
    if not isinstance(rows, list) or not rows:
        fail(f"{path}: /frames must be a non-empty array")
    names = [p[0] for p in skel.phi]

    def lookup(name, where):
        if name not in skel.phi_index:
            fail(f"{where}: unknown DoF {name!r}{suggest(name, names)}")
        return skel.phi_index[name]

    def convert(k, x, where):
        x = num(x, where)
        return skel.angle_to_rad(x, angle_unit) if skel.phi[k][3] == ANGLE else x

    partial = []
    if "dofs" in doc:
        cols = [lookup(n, f"{path}: /dofs/{i}") for i, n in enumerate(doc["dofs"])]
        if len(set(cols)) != len(cols):
            fail(f"{path}: /dofs: duplicate names")
        for fi, row in enumerate(rows):
            if not isinstance(row, list) or len(row) != len(cols):
                fail(f"{path}: /frames/{fi}: expected {len(cols)} numbers")
            partial.append({k: convert(k, x, f"{path}: /frames/{fi}/{i}")
                            for i, (k, x) in enumerate(zip(cols, row))})
    else:
        for fi, row in enumerate(rows):
            if not isinstance(row, dict):
                fail(f"{path}: /frames/{fi}: expected an object (no \"dofs\" given)")
            given = {}
            for n, x in row.items():
                k = lookup(n, f"{path}: /frames/{fi}/{n}")
                given[k] = convert(k, x, f"{path}: /frames/{fi}/{n}")
            partial.append(given)
    return Clip(finish_frames(skel, path, partial), fps)


def read_pose_csv(skel, path, default_fps):
    with open(path, "r", encoding="utf-8", newline="") as f:
        rows = [(ln, row) for ln, row in enumerate(csv.reader(f), start=1)
                if row and any(c.strip() for c in row)]
    if not rows:
        fail(f"{path}: empty CSV")
    hline, header = rows[0]
    header = [h.strip() for h in header]
    lead = header[0] if header[0] in ("time", "frame") else None
    names = [p[0] for p in skel.phi]
    cols = []
    for ci, n in enumerate(header[1:] if lead else header, start=2 if lead else 1):
        if n not in skel.phi_index:
            fail(f"{path}:{hline}:{ci}: unknown DoF {n!r}{suggest(n, names)}")
        cols.append(skel.phi_index[n])
    if len(set(cols)) != len(cols):
        fail(f"{path}:{hline}: duplicate DoF names in the header")
    partial, places = [], []
    for ln, row in rows[1:]:
        if len(row) != len(header):
            fail(f"{path}:{ln}: expected {len(header)} cells, got {len(row)}")
        cells = [c.strip() for c in row]
        if lead:
            p = cells[0]
            try:
                places.append(int(p) if lead == "frame" else float(p))
            except ValueError:
                fail(f"{path}:{ln}:1: bad {lead} {p!r}")
            cells = cells[1:]
        given = {}
        for ci, (k, c) in enumerate(zip(cols, cells), start=2 if lead else 1):
            if c == "":
                continue          # rest value
            try:
                x = float(c)
            except ValueError:
                fail(f"{path}:{ln}:{ci}: not a number: {c!r}")
            if not math.isfinite(x):
                fail(f"{path}:{ln}:{ci}: NaN or Inf")
            given[k] = skel.angle_to_rad(x) if skel.phi[k][3] == ANGLE else x
        partial.append(given)
    if not partial:
        fail(f"{path}: no frames")
    fps = default_fps
    if lead == "frame":
        if places[0] != 0:
            fail(f"{path}: the oracle only handles clips starting at frame 0")
        for a, b in zip(places, places[1:]):
            if b != a + 1:
                fail(f"{path}: frame numbers are not consecutive ({a} then {b})")
    elif lead == "time":
        if places[0] != 0:
            fail(f"{path}: the oracle only handles clips starting at time 0")
        if len(places) > 1:
            spacing = (places[-1] - places[0]) / (len(places) - 1)
            if not spacing > 0:
                fail(f"{path}: times must increase")
            for a, b in zip(places, places[1:]):
                if abs((b - a) - spacing) > 1e-6 * spacing:
                    fail(f"{path}: times are not evenly spaced ({a} then {b})")
            fps = 1.0 / spacing
            if abs(fps - round(fps)) <= 1e-4:
                fps = float(round(fps))
            else:
                warn(f"{path}: frame rate {fps!r} is not a whole number")
    return Clip(finish_frames(skel, path, partial), fps)


# --------------------------------------------------------------------------
# output
# --------------------------------------------------------------------------

def csv_name(name):
    if any(c in name for c in ',"\r\n'):
        return '"' + name.replace('"', '""') + '"'
    return name


def write_world(skel, clip, positions, out):
    if positions:
        out.write("frame,time,joint,x,y,z\n")
    else:
        out.write("frame,time,joint," + ",".join(f"m{r}{c}" for r in range(4)
                                                  for c in range(4)) + "\n")
    for fi, phi in enumerate(clip.frames):
        t = fmt(fi / clip.fps)
        for j, w in zip(skel.joints, skel.world(phi)):
            if positions:
                nums = [w[0][3], w[1][3], w[2][3]]
            else:
                nums = [w[r][c] for r in range(4) for c in range(4)]
            out.write(f"{fi},{t},{csv_name(j.name)}," + ",".join(fmt(x) for x in nums) + "\n")


def self_test():
    """Cross-check the closed forms against each other (different formulas for
    the same rotation) and the number writer against known std::to_chars output."""
    import random
    rnd = random.Random(12345)
    worst = 0.0

    def close(a, b, what):
        nonlocal worst
        d = max(abs(a[i][j] - b[i][j]) for i in range(3) for j in range(3))
        worst = max(worst, d)
        if d > 1e-12:
            fail(f"self-test: {what}: differ by {d}")

    for _ in range(500):
        tx, ty, tz = (rnd.uniform(-7, 7) for _ in range(3))
        close(euler_matrix("xyz", {"x": tx, "y": ty, "z": tz}),
              mul3(rot_z(tz), mul3(rot_y(ty), rot_x(tx))), "explicit xyz vs Rz.Ry.Rx")
        close(universal_matrix("xy", tx, ty), mul3(rot_y(ty), rot_x(tx)),
              "explicit universal xy vs Ry.Rx")
        for letter, vec in UNIT.items():
            close(rodrigues(vec, tx), ELEMENTARY[letter](tx), f"Rodrigues about {letter}")
        a = [rnd.uniform(-1, 1) for _ in range(3)]
        n = math.sqrt(sum(c * c for c in a))
        a = [c / n for c in a]
        h = math.sin(tx / 2)
        close(quat_matrix(a[0] * h, a[1] * h, a[2] * h, math.cos(tx / 2)), rodrigues(a, tx),
              "quaternion vs Rodrigues")
        k = rnd.uniform(0.1, 5)
        close(quat_matrix(2 * k * a[0] * h, 2 * k * a[1] * h, 2 * k * a[2] * h,
                          2 * k * math.cos(tx / 2)), rodrigues(a, tx), "unnormalised quaternion")
        # rotating a about itself leaves it fixed; R^T R = I
        r = rodrigues(a, tx)
        ra = [sum(r[i][j] * a[j] for j in range(3)) for i in range(3)]
        if max(abs(ra[i] - a[i]) for i in range(3)) > 1e-12:
            fail("self-test: Rodrigues does not fix its axis")
        rtr = mul3([[r[j][i] for j in range(3)] for i in range(3)], r)
        close(rtr, I3, "Rodrigues orthonormal")
        # volume keeps the determinant at 1, scale along a letter axis = diag
        s = rnd.uniform(0.1, 5)
        v = volume_matrix((None, tuple(a)), s)
        det = (v[0][0] * (v[1][1] * v[2][2] - v[1][2] * v[2][1])
               - v[0][1] * (v[1][0] * v[2][2] - v[1][2] * v[2][0])
               + v[0][2] * (v[1][0] * v[2][1] - v[1][1] * v[2][0]))
        if abs(det - 1.0) > 1e-12:
            fail(f"self-test: volume determinant {det}")
        for letter, vec in UNIT.items():
            close(axis_scale_matrix((None, vec), s), axis_scale_matrix((letter, vec), s),
                  "scale along a vector axis vs a letter axis")
            close(volume_matrix((None, vec), s), volume_matrix((letter, vec), s),
                  "volume along a vector axis vs a letter axis")
    known = {1.0: "1", -0.0: "0", 0.0: "0", 1.4: "1.4", 0.0001: "1e-04", 0.001: "0.001",
             1e6: "1e+06", 1234567.0: "1234567", 1e16: "1e+16", 0.00015: "0.00015",
             1e-5: "1e-05", 6.123233995736766e-17: "6.123233995736766e-17", -2.5: "-2.5",
             1.0 / 30: "0.03333333333333333", 1.0999999999999999: "1.0999999999999999",
             4002353689016468992.0: "4002353689016468992"}
    for x, want in known.items():
        if fmt(x) != want:
            fail(f"self-test: fmt({x!r}) = {fmt(x)!r}, want {want!r}")
    print(f"{PROG}: self-test passed (largest difference between closed forms {worst:.3g})")


def main(argv=None):
    if argv is None:
        argv = sys.argv[1:]
    if argv == ["--self-test"]:
        try:
            self_test()
        except OracleError as e:
            print(f"{PROG}: error: {e}", file=sys.stderr)
            return 2
        return 0
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    ap.add_argument("skeleton")
    ap.add_argument("pose", nargs="?")
    ap.add_argument("--positions", action="store_true",
                    help="write frame,time,joint,x,y,z instead of the world matrices")
    ap.add_argument("--fps", type=float, default=30.0,
                    help="frame rate of a CSV pose without a time column (default 30)")
    args = ap.parse_args(argv)
    try:
        skel = Skeleton(args.skeleton)
        if args.pose is None:
            clip = Clip([skel.rest_frame()], 30)
        elif args.pose.lower().endswith(".csv"):
            clip = read_pose_csv(skel, args.pose, args.fps)
        else:
            clip = read_pose_json(skel, args.pose)
        write_world(skel, clip, args.positions, sys.stdout)
    except OracleError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
