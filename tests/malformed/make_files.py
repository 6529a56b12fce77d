#!/usr/bin/env python3
"""Makes the small hand-made inputs of tests/malformed/files/ (not run by the tests: the files are
committed; rerun this only to change them, deterministically).

Each fault's place is marked in the text written here; its LINE:COL comes from the marker's byte
offset, independently of posec. With --check, compares those with the LINE:COL (or LINE) that
expected.tsv gives for the same files.
"""
import base64, json, os, random, struct, sys

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, 'files')
os.makedirs(OUT, exist_ok=True)

# ---------------------------------------------------------------- a minimal skinned, animated glTF
times = struct.pack('<2f', 0.0, 1.0)
quats = struct.pack('<8f', 0,0,0,1, 0,0.70710677,0,0.70710677)
BIN = times + quats  # 40 bytes
def model(uri=True):
    m = {
      "asset": {"version": "2.0"},
      "scene": 0, "scenes": [{"nodes": [0]}],
      "nodes": [{"name": "root", "children": [1]}, {"name": "arm", "translation": [0, 1, 0]}],
      "skins": [{"joints": [0, 1]}],
      "animations": [{"channels": [{"sampler": 0, "target": {"node": 1, "path": "rotation"}}],
                      "samplers": [{"input": 0, "output": 1, "interpolation": "LINEAR"}]}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
                    {"bufferView": 1, "componentType": 5126, "count": 2, "type": "VEC4"}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 8}, {"buffer": 0, "byteOffset": 8, "byteLength": 32}],
      "buffers": [{"byteLength": 40}],
    }
    if uri: m["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(BIN).decode()
    return m
def gltf(m): return (json.dumps(m, indent=1) + "\n").encode()
def glb(m, binary=BIN, length=None, jlen=None, blen=None, version=2):
    j = json.dumps(m, separators=(',', ':')).encode()
    j += b' ' * (-len(j) % 4)
    b = binary + b'\0' * (-len(binary) % 4)
    body = struct.pack('<II', len(j) if jlen is None else jlen, 0x4E4F534A) + j + struct.pack('<II', len(b) if blen is None else blen, 0x004E4942) + b
    total = 12 + len(body)
    return struct.pack('<4sII', b'glTF', version, total if length is None else length) + body

MARK = b'\x00MARK\x00'
located = {}

def loc(data, offset):
    line = data.count(b'\n', 0, offset) + 1
    start = data.rfind(b'\n', 0, offset) + 1
    return f'{line}:{offset - start + 1}'

def W(name, data):
    if isinstance(data, str):
        data = data.encode('utf-8', 'surrogateescape')
    at = data.find(MARK)
    if at >= 0:
        data = data.replace(MARK, b'')
        located[name] = loc(data, at)
    with open(os.path.join(OUT, name), 'wb') as f:
        f.write(data)

M = MARK.decode()

# ---------------------------------------------------------------- BVH
BVH = """HIERARCHY
ROOT Hips
{
\tOFFSET 0 0 0
\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
\tJOINT Spine
\t{
\t\tOFFSET 0 10 0
\t\tCHANNELS 3 Zrotation Xrotation Yrotation
\t\tEnd Site
\t\t{
\t\t\tOFFSET 0 5 0
\t\t}
\t}
}
MOTION
Frames: 3
Frame Time: 0.0333333
0 90 0 0 0 0 0 0 0
1 91 0 5 0 0 1 2 3
2 92 0 10 0 0 2 4 6
"""
def cut_after(text, piece, occurrence=1):
    i = -1
    for _ in range(occurrence):
        i = text.index(piece, i + 1)
    return text[:i + len(piece)]

W('bvh-empty.bvh', M)
W('bvh-trunc-after-hierarchy.bvh', 'HIERARCHY\n' + M)
W('bvh-trunc-root-name.bvh', 'HIERARCHY\nROOT' + M)
W('bvh-trunc-in-joint.bvh', cut_after(BVH, '\t\tOFFSET 0 10 0\n') + M)
W('bvh-trunc-in-offset.bvh', cut_after(BVH, '\t\tOFFSET 0 10') + M)
W('bvh-trunc-in-channels.bvh', cut_after(BVH, '\t\tCHANNELS ') + M + '3 Zrotation Xrotation')
W('bvh-trunc-in-end-site.bvh', cut_after(BVH, '\t\t\tOFFSET 0 5 0\n') + M)
W('bvh-trunc-after-motion.bvh', cut_after(BVH, 'MOTION\n') + M)
W('bvh-trunc-after-frames-colon.bvh', cut_after(BVH, 'Frames:') + M)
W('bvh-trunc-after-frames-line.bvh', cut_after(BVH, 'Frames: 3\n') + M)
W('bvh-trunc-after-frame-time.bvh', cut_after(BVH, 'MOTION\n') + M + 'Frames: 3\nFrame Time: 0.0333333\n')
W('bvh-trunc-mid-motion-line.bvh', cut_after(BVH, '2 92 0 10') + M)
W('bvh-trunc-mid-number.bvh', cut_after(BVH, '2 92 0 10 0 0 2 4 ') + M + '6e')
W('bvh-missing-motion.bvh', cut_after(BVH, '}\n', 3) + M)
W('bvh-frames-huge.bvh', BVH.replace('Frames: 3', M + 'Frames: 999999999999'))
W('bvh-huge-number-motion.bvh', BVH.replace('1 91 0 5', '1 91 0 ' + M + '1e400'))
W('bvh-huge-number-offset.bvh', BVH.replace('OFFSET 0 10 0', 'OFFSET 0 ' + M + '1e400 0'))
W('bvh-nan-motion.bvh', BVH.replace('2 92 0 10 0 0 2 4 6', '2 92 0 10 0 0 2 ' + M + 'nan 6'))
W('bvh-nan-offset.bvh', BVH.replace('OFFSET 0 5 0', 'OFFSET ' + M + 'NaN 5 0'))
W('bvh-inf-motion.bvh', BVH.replace('1 91 0 5 0 0 1 2 3', '1 91 0 5 0 0 1 ' + M + '-inf 3'))
W('bvh-infinity-offset.bvh', BVH.replace('\tOFFSET 0 0 0', '\tOFFSET 0 0 ' + M + 'Infinity'))
# Denormals are valid numbers: posec must read them and go on to the stated fault after them.
W('bvh-denormal-then-extra-number.bvh', BVH
  .replace('OFFSET 0 10 0', 'OFFSET 4.9e-324 10 -2.2250738585072014e-309')
  .replace('0 90 0 0 0 0 0 0 0', '5e-324 90 0 -4.9e-324 0 0 1e-310 0 0')
  .replace('1 91 0 5 0 0 1 2 3', '1 91 0 5 0 0 1 2 3 ' + M + '2.5e-320'))
W('bvh-frame-time-denormal.bvh', BVH.replace('Frame Time: 0.0333333', 'Frame Time: ' + M + '5e-324'))
W('bvh-duplicate-joint-name.bvh', BVH.replace('\t}\n}\n', '\t}\n\t' + M + 'JOINT Spine\n\t{\n\t\tOFFSET 0 -10 0\n\t}\n}\n'))
W('bvh-empty-joint-name.bvh', BVH.replace('\tJOINT Spine', '\tJOINT ' + M))
W('bvh-invalid-utf8-name.bvh', BVH.encode().replace(b'JOINT Spine', b'JOINT Sp' + MARK + b'\xffine'))
W('bvh-invalid-utf8-name-overlong.bvh', BVH.encode().replace(b'JOINT Spine', b'JOINT Spine' + MARK + b'\xc0\xaf'))
# CRLF on some lines, LF on others: line numbers must count either ending once.
lines = BVH.replace('2 92 0 10 0 0 2 4 6', '2 92 0 10 0 0 2 ' + M + '4x 6').split('\n')
W('bvh-crlf-mixed.bvh', ''.join(l + ('\r\n' if i % 3 != 1 else '\n') for i, l in enumerate(lines[:-1])))
# No channels: every motion line is empty, so only the count of lines can prove Frames: (4 here,
# over 3 lines).
W('bvh-zero-channels-frames-mismatch.bvh', 'HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 0\n}\nMOTION\n' + M + 'Frames: 4\nFrame Time: 0.1\n\n\n\n')
rng = random.Random(2026)
W('bvh-binary-garbage.bvh', b'\xff' + bytes(rng.randrange(256) for _ in range(1023)))

# ---------------------------------------------------------------- skeleton JSON
SK_HEAD = '{"format": "posec-skeleton", "version": 1,\n "joints": [\n'
W('skel-empty.skeleton.json', M)
W('skel-trunc-mid-object.skeleton.json', SK_HEAD + '  {"name": "root", "type": "fixed"' + M)
W('skel-trunc-after-comma.skeleton.json', SK_HEAD + '  {"name": "root", "type": "fixed"},\n' + M)
W('skel-binary-garbage.skeleton.json', MARK + b'\xff' + bytes(r.randrange(256) for r in [random.Random(7)] for _ in range(1023)))
W('skel-duplicate-joint-name.skeleton.json', SK_HEAD +
  '  {"name": "root", "type": "fixed"},\n  {"name": "arm", "parent": "root", "type": "hinge", "axis": "x"},\n'
  '  {"name": "arm", "parent": "root", "type": "hinge", "axis": "y"}\n ]}\n')
W('skel-empty-joint-name.skeleton.json', SK_HEAD +
  '  {"name": "root", "type": "fixed"},\n  {"name": "", "parent": "root", "type": "fixed"}\n ]}\n')
W('skel-duplicate-key.skeleton.json', SK_HEAD +
  '  {"name": "root", "type": "fixed", "type": "hinge", "axis": "x"}\n ]}\n')
W('skel-invalid-utf8-name.skeleton.json', (SK_HEAD + '  {"name": "ro').encode() + MARK + b'\xffot", "type": "fixed"}\n ]}\n')
# The same digits as a string earlier in the file: the error must point at the number itself.
W('skel-huge-number.skeleton.json', '{"format": "posec-skeleton", "version": 1, "name": "1e400",\n "joints": [\n'
  '  {"name": "root", "type": "fixed",\n   "offset": [0, ' + M + '1e400, 0]}\n ]}\n')
W('skel-nan.skeleton.json', SK_HEAD + '  {"name": "root", "type": "fixed", "offset": [' + M + 'NaN, 0, 0]}\n ]}\n')
W('skel-infinity.skeleton.json', SK_HEAD + '  {"name": "root", "type": "fixed", "offset": [0, ' + M + '-Infinity, 0]}\n ]}\n')
# Denormal limits read exactly make the default rest value 0 fall outside them.
W('skel-denormal-limits.skeleton.json', SK_HEAD +
  '  {"name": "root", "type": "hinge", "axis": "x", "limits": {"angle": [5e-324, 1e-323]}}\n ]}\n')
W('skel-crlf-mixed.skeleton.json', '{"format": "posec-skeleton", "version": 1,\r\n "joints": [\n'
  '  {"name": "root", "type": "fixed"},\r\n  {"name": "arm", "parent": "root"\n   ' + M + '"type": "fixed"}\r\n ]}\r\n')

# ---------------------------------------------------------------- pose JSON (tests/fixtures/pose/skeleton.json)
PJ = '{"format": "posec-pose", "version": 1,\n "frames": ['
W('pose-json-trunc-mid-object.pose.json', PJ + '{"elbow.angle": 4' + M)
W('pose-json-trunc-mid-array.pose.json', PJ + '{"elbow.angle": 4},\n' + M)
W('pose-json-binary-garbage.pose.json', MARK + b'\xfe' + bytes(r.randrange(256) for r in [random.Random(8)] for _ in range(511)))
W('pose-json-duplicate-key.pose.json', PJ + '{"elbow.angle": 4}, {"elbow.angle": 5, "elbow.angle": 6}]}\n')
W('pose-json-empty-dof-name.pose.json', PJ + '{"elbow.angle": 4}, {"": 5}]}\n')
W('pose-json-duplicate-dofs.pose.json', '{"format": "posec-pose", "version": 1,\n "dofs": ["elbow.angle", "shoulder.rx", "elbow.angle"],\n "frames": [[1, 2, 3]]}\n')
W('pose-json-empty-dofs-name.pose.json', '{"format": "posec-pose", "version": 1,\n "dofs": ["elbow.angle", ""],\n "frames": [[1, 2]]}\n')
W('pose-json-invalid-utf8.pose.json', (PJ + '{"elb').encode() + MARK + b'\xffow.angle": 4}]}\n')
W('pose-json-huge-number.pose.json', '{"format": "posec-pose", "version": 1, "fps": ' + M + '1e400,\n "frames": [{"elbow.angle": 4}]}\n')
W('pose-json-infinity.pose.json', PJ + '{"elbow.angle": 4}, {"elbow.angle": ' + M + 'Infinity}]}\n')
W('pose-json-nan.pose.json', PJ + '{"elbow.angle": ' + M + 'NaN}]}\n')
# A denormal frame rate is a positive number, but 1/fps is infinite: no usable frame time.
W('pose-json-fps-denormal.pose.json', '{"format": "posec-pose", "version": 1, "fps": 1e-310,\n "frames": [{"elbow.angle": 4}, {"elbow.angle": 5}]}\n')
W('pose-json-denormal-then-long-row.pose.json', '{"format": "posec-pose", "version": 1,\n "dofs": ["elbow.angle", "shoulder.rx"],\n'
  ' "frames": [[4.9e-324, -2.2250738585072014e-309], [1e-310, 2, 3]]}\n')
W('pose-json-crlf-mixed.pose.json', '{"format": "posec-pose",\r\n "version": 1,\n "frames": [\r\n  {"elbow.angle": 4},\n  {"elbow.angle": 5}\r\n  ' + M + '{"elbow.angle": 6}\n ]}\r\n')

# ---------------------------------------------------------------- pose CSV
HDR = 'time,shoulder.rx,elbow.angle\n'
W('pose-csv-empty.pose.csv', '')
W('pose-csv-header-only.pose.csv', M + HDR)
W('pose-csv-trunc-mid-row.pose.csv', HDR + '0,1,2\n0.1,3,4\n' + M + '0.2,5')
W('pose-csv-binary-garbage.pose.csv', MARK + b'\xfd\x01\x02' + bytes(b for b in (r.randrange(256) for r in [random.Random(9)] for _ in range(1024)) if b not in (10, 13, 44)))
W('pose-csv-duplicate-column.pose.csv', 'time,elbow.angle,shoulder.rx,' + M + 'elbow.angle\n0,1,2,3\n')
W('pose-csv-empty-column-name.pose.csv', 'time,elbow.angle,' + M + ',shoulder.rx\n0,1,2,3\n')
W('pose-csv-nan.pose.csv', HDR + '0,1,2\n0.1,' + M + 'NaN,4\n')
W('pose-csv-inf.pose.csv', HDR + '0,1,2\n0.1,3,' + M + '-inf\n')
W('pose-csv-huge-number.pose.csv', HDR + '0,1,2\n0.1,' + M + '1e400,4\n')
W('pose-csv-denormal-then-bad.pose.csv', HDR + '0,4.9e-324,2\n0.1,-2.2250738585072014e-309,1e-310\n0.2,3,' + M + '4..5\n')
# Times 5e-324 apart: a frame rate of 1/5e-324 = infinity.
W('pose-csv-time-denormal.pose.csv', HDR + '0,1,2\n' + M + '5e-324,3,4\n')
W('pose-csv-crlf-mixed.pose.csv', 'time,shoulder.rx,elbow.angle\r\n0,1,2\n0.1,3,4\r\n\r\n0.2,5,6\n0.3,7,' + M + '8;\r\n')
W('pose-csv-unterminated-quote.pose.csv', HDR + '0,1,2\n0.1,' + M + '"3,4\n')
W('pose-csv-limits-error.pose.csv', HDR + '0,1,2\n0.1,3,' + M + '200\n0.2,5,6\n')

# ---------------------------------------------------------------- world CSV (posec diff)
WH = 'frame,time,joint,m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23,m30,m31,m32,m33\n'
ROW = '1,0,0,0,0,1,0,1.4,0,0,1,0,0,0,0,1'
W('world-empty.csv', '')
W('world-semicolon-header.csv', M + WH.replace(',', ';') + '0;0;shoulder;' + ROW.replace(',', ';') + '\n')
W('world-bad-header.csv', M + 'frame,time,joint,x,y\n0,0,shoulder,0,1.4\n')
W('world-binary-garbage.csv', MARK + b'\xfc' + bytes(r.randrange(256) for r in [random.Random(10)] for _ in range(511)))
W('world-trunc-mid-row.csv', WH + '0,0,shoulder,' + ROW + '\n' + M + '0,0,elbow,1,0,0,0,0,1,0,1.1')
W('world-nan.csv', WH + '0,0,shoulder,1,0,0,0,0,1,0,' + M + 'nan,0,0,1,0,0,0,0,1\n')
W('world-huge-number.csv', WH + '0,0,shoulder,1,0,0,' + M + '1e400,0,1,0,1.4,0,0,1,0,0,0,0,1\n')
W('world-denormal-then-bad.csv', WH + '0,0,shoulder,4.9e-324,0,0,-2.2250738585072014e-309,0,1,0,1.4,0,0,1,0,0,0,0,1\n'
  '0,0,elbow,1,0,0,0,0,1,0,1.1,0,0,1,1e-310,0,0,0,' + M + '1x\n')
W('world-duplicate-joint.csv', WH + '0,0,shoulder,' + ROW + '\n0,0,elbow,' + ROW + '\n' + M + '0,0,shoulder,' + ROW + '\n')
W('world-empty-joint-name.csv', WH + '0,0,shoulder,' + ROW + '\n0,0,' + M + ',' + ROW + '\n')
W('world-frame-huge.csv', WH + '0,0,shoulder,' + ROW + '\n' + M + '999999999999,0,shoulder,' + ROW + '\n')
W('world-frame-1e300.csv', WH + '0,0,shoulder,' + ROW + '\n' + M + '1e300,0,shoulder,' + ROW + '\n')
W('world-crlf-mixed.csv', WH.replace('\n', '\r\n') + '0,0,shoulder,' + ROW + '\n0,0,elbow,' + ROW + '\r\n'
  '0,0,wrist,1,0,0,0,0,1,0,' + M + 'inf,0,0,1,0,0,0,0,1\n')

# ---------------------------------------------------------------- glTF JSON
def Wm(name, edit):
    m = model()
    edit(m)
    W(name, gltf(m))
W('gltf-empty.gltf', b'')
W('gltf-trunc.gltf', gltf(model())[:300])
W('gltf-binary-garbage.gltf', b'\xfb' + bytes(r.randrange(256) for r in [random.Random(11)] for _ in range(511)))
W('gltf-invalid-utf8-name.gltf', gltf(model()).replace(b'"arm"', b'"a\xffm"'))
W('gltf-huge-number.gltf', gltf(model()).replace(b'"translation": [\n    0,\n    1,', b'"translation": [\n    0,\n    1e400,'))
Wm('gltf-accessor-count-outside.gltf', lambda m: m['accessors'][1].update(count=3))
Wm('gltf-accessor-offset-outside.gltf', lambda m: m['accessors'][1].update(byteOffset=4))
Wm('gltf-accessor-offset-overflow.gltf', lambda m: m['accessors'][1].update(byteOffset=18446744073709551612))
Wm('gltf-accessor-count-overflow.gltf', lambda m: m['accessors'][1].update(count=4611686018427387904))
Wm('gltf-accessor-missing-view.gltf', lambda m: m['accessors'][0].update(bufferView=7))
Wm('gltf-bufferview-length-outside.gltf', lambda m: m['bufferViews'][1].update(byteLength=40))
Wm('gltf-bufferview-offset-outside.gltf', lambda m: m['bufferViews'][1].update(byteOffset=36))
Wm('gltf-bufferview-offset-overflow.gltf', lambda m: m['bufferViews'][1].update(byteOffset=18446744073709551600))
Wm('gltf-bufferview-missing-buffer.gltf', lambda m: m['bufferViews'][1].update(buffer=3))
Wm('gltf-buffer-bytelength-too-large.gltf', lambda m: m['buffers'][0].update(byteLength=400))
Wm('gltf-buffer-missing-file.gltf', lambda m: m['buffers'][0].update(uri='gltf-buffer-missing-file.bin'))
Wm('gltf-node-cycle.gltf', lambda m: m['nodes'][1].update(children=[0]))
Wm('gltf-skin-missing-node.gltf', lambda m: m['skins'][0].update(joints=[0, 5]))
Wm('gltf-animation-missing-node.gltf', lambda m: m['animations'][0]['channels'][0]['target'].update(node=9))
Wm('gltf-animation-missing-sampler.gltf', lambda m: m['animations'][0]['channels'][0].update(sampler=4))
Wm('gltf-bad-interpolation.gltf', lambda m: m['animations'][0]['samplers'][0].update(interpolation='CUBIC'))
# Three keyframes at 0, 1 and 3e38 s: resampling at 30 fps would need 9e39 frames.
def huge_time(m):
    t = struct.pack('<3f', 0.0, 1.0, 3e38)
    q = struct.pack('<12f', 0, 0, 0, 1, 0, 0.70710677, 0, 0.70710677, 0, 0, 0, 1)
    m['accessors'] = [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "SCALAR", "min": [0], "max": [3e38]},
                      {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC4"}]
    m['bufferViews'] = [{"buffer": 0, "byteOffset": 0, "byteLength": 12}, {"buffer": 0, "byteOffset": 12, "byteLength": 48}]
    m['buffers'] = [{"byteLength": 60, "uri": "data:application/octet-stream;base64," + base64.b64encode(t + q).decode()}]
Wm('gltf-animation-time-huge.gltf', huge_time)

# ---------------------------------------------------------------- GLB
g = glb(model(False))
W('glb-empty.glb', b'')
W('glb-trunc-header.glb', g[:9])
W('glb-trunc-json-chunk.glb', g[:100])
W('glb-trunc-bin-chunk.glb', g[:len(g) - 20])
W('glb-length-too-large.glb', glb(model(False), length=len(g) + 100))
W('glb-length-too-small.glb', glb(model(False), length=len(g) - 100))
W('glb-json-chunk-length-overflow.glb', glb(model(False), jlen=0xFFFFFFF0))
W('glb-bin-chunk-length-overflow.glb', glb(model(False), blen=0xFFFFFFF0))
W('glb-bin-chunk-too-short.glb', glb(model(False), binary=BIN[:24]))
m = model(False); m['buffers'][0]['byteLength'] = 4000
W('glb-buffer-bytelength-too-large.glb', glb(m))
m = model(False); m['accessors'][1]['count'] = 3
W('glb-accessor-count-outside.glb', glb(m))
W('glb-binary-garbage.glb', b'\xfa' + bytes(r.randrange(256) for r in [random.Random(12)] for _ in range(1023)))
W('glb-magic-then-garbage.glb', b'glTF' + bytes(r.randrange(256) for r in [random.Random(13)] for _ in range(1020)))
W('glb-version-1.glb', glb(model(False), version=1))

if '--check' in sys.argv:
    bad = 0
    for row in open(os.path.join(HERE, 'expected.tsv')):
        fields = row.rstrip('\n').split('\t')
        if len(fields) != 4 or fields[0] not in located:
            continue
        want = located[fields[0]]
        got = fields[2]
        if got != want and not (':' not in got and want.split(':')[0] == got):
            print(f'{fields[0]}: expected.tsv says {got}, the marker is at {want}')
            bad += 1
    print(f'{len(located)} marked faults, {bad} disagreeing with expected.tsv')
    sys.exit(1 if bad else 0)
for name in sorted(located):
    print(f'{name}\t{located[name]}')
