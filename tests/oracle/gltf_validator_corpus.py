#!/usr/bin/env python3
"""posec over the Khronos glTF-Validator's own test corpus (base specification).

usage: gltf_validator_corpus.py POSEC CORPUS_DIR [--three ORACLE_DIR] [--table FILE.md] [--extra DIR]

For every .gltf/.glb of CORPUS_DIR (each with the validator's expected report, FILE.report.json,
beside it) this runs `posec convert FILE -o OUT.csv --csv positions` and prints the validator's
verdict (its error codes, or none) beside posec's (read, or the first line of its error); it also
runs `posec render FILE`, which reads the skinned meshes too. It fails when:
  - posec (either command) crashes, hangs (30 s) or exits with anything but 0 or 2;
  - a file the validator finds valid and that has nodes is refused (unless listed in EXCEPTIONS
    with the reason), or one it finds faults in is read (unless listed in INVALID_READ with why);
  - a valid file without nodes is refused with any other message than "has no nodes";
  - a refusal does not name where the fault is: a JSON pointer, a GLB byte offset, or a LINE:COL
    of the JSON text;
  - a refused run leaves its output behind.
With --three (the folder of three_gltf_positions.mjs, its node_modules installed), the world
positions posec reads of every valid file with nodes are compared with three.js's GLTFLoader and
AnimationMixer at posec's frame times (compare_positions.mjs, within 1e-5 of the skeleton's size,
a skeleton of no size passing only at 0), as are those of every glTF in DIR (--extra: files with
real motion, which the corpus lacks). Exit 0 when everything holds, 1 otherwise, 77 when the
corpus is absent.
"""

import json
import os
import re
import struct
import subprocess
import sys
import tempfile

# Valid files with nodes that posec refuses, each with its reason. None today.
EXCEPTIONS = {}

# Files the validator finds faults in that posec reads, each with why: the faults lie in what
# `convert` does not use, or do not change what it reads. Any other invalid file read is a failure.
MESH = "a fault in the mesh or its skinning data, which convert does not read"
INVALID_READ = {
    "animation/channel_node_no_morphs.gltf": "a morph weights channel: posec reads no morph weights",
    "animation/sampler_input_no_bounds.gltf": "the time accessor lacks min and max, which posec does not need",
    "mesh_data/joints_no_weights.gltf": MESH,
    "mesh_data/joints_weights_complex.gltf": MESH,
    "node/empty_children_array.gltf": "an empty children array: the same tree as none",
    "node/node_skin_without_skinned_mesh.gltf": MESH,
    "node/node_weights_invalid.gltf": "morph weights on a node: posec reads none",
    "node/skin_with_no_mesh.gltf": "a node's skin without a mesh: the skin's joints are read all the same",
    "node/weights_with_no_mesh.gltf": "morph weights on a node: posec reads none",
    "skin/buffer_view_bytestride.gltf": "inverse bind matrices, read with the mesh only",
    "skin/ibm_invalid_count.gltf": "inverse bind matrices, read with the mesh only",
    "skin/ibm_invalid_format.gltf": "inverse bind matrices, read with the mesh only",
    "skin/no_common_root.gltf": "joints without a common root: posec's skeleton may have several roots",
    "skin/no_joints_in_scene.gltf": "the skinned node is outside the scene: the skin's joints are read all the same",
    "skin/skeleton_invalid.gltf": "skin.skeleton, which posec does not use",
    "skin_data/invalid_ibm.gltf": "inverse bind matrices, read with the mesh only",
}

# Valid files posec reads that three.js's GLTFLoader does not load, so there is nothing to compare.
THREE_CANNOT = {
    "root/named_objects.gltf": "its buffer has no uri (valid in a .gltf when nothing is read from it), and "
                               "GLTFLoader loads the mesh that uses it",
    "root/unused_objects.gltf": "as root/named_objects.gltf",
}

# Where a refusal says the fault is: a JSON pointer ("(document)" for the root), a GLB byte, a
# LINE:COL of the JSON text.
LOCATED = re.compile(r": /[^ ]*: |: \(document\): |: GLB byte \d+|:\d+:\d+: ")


def document(path):
    with open(path, "rb") as f:
        data = f.read()
    try:
        if data[:4] == b"glTF":
            length = struct.unpack("<I", data[12:16])[0]
            return json.loads(data[20:20 + length])
        return json.loads(data)
    except (ValueError, struct.error, UnicodeDecodeError):
        return None


def has_nodes(doc):
    return isinstance(doc, dict) and isinstance(doc.get("nodes"), list) and len(doc["nodes"]) > 0


def run(cmd, env=None, timeout=30):
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
        return p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired:
        return None, "", "timed out after %d s" % timeout


def compare_with_three(posec, three_dir, path, doc, out_csv, scratch):
    """Positions posec read of `path` (out_csv) against three.js's; returns a failure or None."""
    times = []
    with open(out_csv) as f:
        next(f)
        for line in f:
            frame, time = line.split(",")[:2]
            if not times or times[-1][0] != frame:
                times.append((frame, float(time)))
    env = dict(os.environ)
    env["THREE_SAMPLE_AT"] = "%.17g:%d" % (times[1][1] - times[0][1] if len(times) > 1 else 1.0, len(times))
    if not doc.get("skins"):
        env["THREE_JOINTS"] = "scene"
    three_csv = os.path.join(scratch, "three.csv")
    code, out, err = run(["node", os.path.join(three_dir, "three_gltf_positions.mjs"), path], env=env, timeout=60)
    # Exit 3 after the positions: three logged something (e.g. that it ignores a primitive's
    # extras) and went on; the positions are still three's.
    if code != 0 and not (code == 3 and out.startswith("frame,time,joint")):
        return "three.js: " + err.strip().splitlines()[-1] if err.strip() else "three.js exit %s" % code
    with open(three_csv, "w") as f:
        f.write(out)
    code, out, err = run(["node", os.path.join(three_dir, "compare_positions.mjs"), "--float32", out_csv, three_csv],
                         timeout=60)
    summary = [l for l in out.splitlines() if l.startswith("summary:")]
    if code == 0:
        return None
    # A skeleton of no size (every node at the origin): compare_positions' ratio is 0/0.
    if summary and re.search(r" max=0(\.0+)?(e[+-]?\d+)? ", summary[0]) and "missing=0" in summary[0]:
        return None
    return "positions differ from three.js: " + (summary[0] if summary else err.strip())


def main():
    args = sys.argv[1:]
    three_dir = table_path = None
    if "--three" in args:
        i = args.index("--three")
        three_dir = args[i + 1]
        del args[i:i + 2]
    if "--table" in args:
        i = args.index("--table")
        table_path = args[i + 1]
        del args[i:i + 2]
    extra = None
    if "--extra" in args:
        i = args.index("--extra")
        extra = args[i + 1]
        del args[i:i + 2]
    if len(args) != 2:
        sys.exit(__doc__)
    posec, corpus = args
    if not os.path.isdir(corpus):
        print("gltf_validator_corpus: %s is absent: skipped" % corpus)
        sys.exit(77)
    files = sorted(os.path.relpath(os.path.join(d, f), corpus) for d, _, fs in os.walk(corpus) for f in fs
                   if f.endswith((".gltf", ".glb")))
    failures, rows = [], []
    counts = {"valid read": 0, "valid refused": 0, "invalid read": 0, "invalid refused": 0}
    compared = 0
    with tempfile.TemporaryDirectory() as scratch:
        for name in files:
            path = os.path.join(corpus, name)
            with open(path + ".report.json") as f:
                report = json.load(f)
            errors = [m["code"] for m in report["issues"]["messages"] if m["severity"] == 0]
            doc = document(path)
            out_csv = os.path.join(scratch, "out.csv")
            if os.path.exists(out_csv):
                os.remove(out_csv)
            code, _, err = run([posec, "convert", path, "-o", out_csv, "--csv", "positions"])
            first_error = next((l for l in err.splitlines() if l.startswith("posec: error:")), err.strip())
            first_error = first_error.replace(path, name)
            verdict = "read" if code == 0 else first_error
            rows.append((name, ", ".join(sorted(set(errors))) or "valid", verdict))
            counts[("valid " if not errors else "invalid ") + ("read" if code == 0 else "refused")] += 1
            if code not in (0, 2):
                failures.append("%s: posec %s: %s" % (name, "hung" if code is None else "exit %d" % code, err.strip()[-300:]))
                continue
            # render reads the skinned meshes too: it must read or refuse, never crash or hang.
            png = os.path.join(scratch, "out.png")
            render_code, _, render_err = run([posec, "render", path, "-o", png])
            if render_code not in (0, 2):
                failures.append("%s: posec render %s: %s" % (name, "hung" if render_code is None else "exit %d" % render_code,
                                                            render_err.strip()[-300:]))
            if os.path.exists(png):
                os.remove(png)
            if code == 2:
                if os.path.exists(out_csv):
                    failures.append("%s: refused, but left %s behind" % (name, out_csv))
                if not LOCATED.search(first_error):
                    failures.append("%s: the refusal names no JSON pointer, GLB byte or LINE:COL: %s" % (name, first_error))
            if errors:
                if code == 0 and name not in INVALID_READ:
                    failures.append("%s: read, though the validator finds %s" % (name, ", ".join(sorted(set(errors)))))
                continue
            if has_nodes(doc) and code != 0 and name not in EXCEPTIONS:
                failures.append("%s: valid, with nodes, refused: %s" % (name, first_error))
            if not has_nodes(doc) and (code != 2 or "has no nodes: nothing to convert" not in first_error):
                failures.append("%s: valid, without nodes: expected 'has no nodes', got: %s" % (name, verdict))
            if code == 0 and three_dir is not None and name not in THREE_CANNOT:
                problem = compare_with_three(posec, three_dir, path, doc, out_csv, scratch)
                compared += 1
                if problem:
                    failures.append("%s: %s" % (name, problem))
        # Files of posec's own (samples/gltf): read, and where three.js is at hand, the same positions.
        for name in sorted(os.listdir(extra)) if extra else []:
            if not name.endswith((".gltf", ".glb")):
                continue
            path = os.path.join(extra, name)
            out_csv = os.path.join(scratch, "out.csv")
            # At the file's frames, and between its keys (30 fps: slerp and CUBICSPLINE at work).
            for options in ([], ["--resample", "30"]):
                code, _, err = run([posec, "convert", path, "-o", out_csv, "--csv", "positions"] + options)
                if code != 0:
                    failures.append("%s %s: not read: %s" % (path, " ".join(options), err.strip()))
                elif three_dir is not None:
                    problem = compare_with_three(posec, three_dir, path, document(path), out_csv, scratch)
                    compared += 1
                    if problem:
                        failures.append("%s %s: %s" % (path, " ".join(options), problem))
    width = max(len(r[0]) for r in rows)
    for name, validator, verdict in rows:
        print("%-*s  validator: %-40s  posec: %s" % (width, name, validator[:40], verdict))
    if table_path:
        with open(table_path, "w") as f:
            f.write("| file | validator (errors) | posec |\n|---|---|---|\n")
            for name, validator, verdict in rows:
                f.write("| %s | %s | %s |\n" % (name, validator, verdict.replace("|", "\\|")))
    print("files: %d; %s; compared with three.js: %d" %
          (len(files), ", ".join("%s %d" % kv for kv in counts.items()), compared))
    for name, reason in EXCEPTIONS.items():
        print("exception: %s: %s" % (name, reason))
    for name, reason in INVALID_READ.items():
        print("read despite the validator's errors: %s: %s" % (name, reason))
    for name, reason in THREE_CANNOT.items():
        print("not compared with three.js: %s: %s" % (name, reason))
    for f in failures:
        print("FAIL " + f)
    print("%d failed" % len(failures))
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
