#!/usr/bin/env bash
# Writes the large malformed inputs into DIR (they are made at test time, never committed).
# Each one is broken only at its very end, so that posec has to read all of it first.
# Usage: generate.sh DIR
# The locations in expected.tsv follow from the exact text written here: change both together.
set -euo pipefail
dir=${1:?usage: generate.sh DIR}
mkdir -p "$dir"
export LC_ALL=C

# A 10,000-deep chain of joints whose outermost "}" is missing: MOTION comes first (line 50001).
awk 'BEGIN {
  n = 10000
  print "HIERARCHY"; print "ROOT J0"; print "{"; print "OFFSET 0 0 0"
  print "CHANNELS 3 Xposition Yposition Zposition"
  for (i = 1; i < n; i++) { print "JOINT J" i; print "{"; print "OFFSET 0 1 0"; print "CHANNELS 1 Zrotation" }
  for (i = 1; i < n; i++) print "}"
  print "MOTION"; print "Frames: 1"; print "Frame Time: 0.1"
  printf "0 0 0"; for (i = 1; i < n; i++) printf " 1"; printf "\n"
}' > "$dir/bvh-deep-10000-unclosed.bvh"

# The same chain, complete, with a bad number at the end of its last motion line (line 50006,
# column 20003).
awk 'BEGIN {
  n = 10000
  print "HIERARCHY"; print "ROOT J0"; print "{"; print "OFFSET 0 0 0"
  print "CHANNELS 3 Xposition Yposition Zposition"
  for (i = 1; i < n; i++) { print "JOINT J" i; print "{"; print "OFFSET 0 1 0"; print "CHANNELS 1 Zrotation" }
  for (i = 0; i < n; i++) print "}"
  print "MOTION"; print "Frames: 2"; print "Frame Time: 0.1"
  for (f = 0; f < 2; f++) {
    printf "0 0 0"
    for (i = 1; i < n; i++) printf((f == 1 && i == n - 1) ? " x" : " 1")
    printf "\n"
  }
}' > "$dir/bvh-deep-10000-bad-number.bvh"

# 100,000 joints (a root with 99,999 children, 300,003 channels); the second motion line is one
# number short (line 500006, which ends at column 600003).
awk 'BEGIN {
  n = 100000
  print "HIERARCHY"; print "ROOT J0"; print "{"; print "\tOFFSET 0 0 0"
  print "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
  for (i = 1; i < n; i++) {
    print "\tJOINT J" i; print "\t{"; print "\t\tOFFSET 0 1 0"
    print "\t\tCHANNELS 3 Zrotation Xrotation Yrotation"; print "\t}"
  }
  print "}"; print "MOTION"; print "Frames: 2"; print "Frame Time: 0.1"
  for (f = 0; f < 2; f++) {
    printf "0 0 0 0 0 0"
    for (i = 1; i < n - 1; i++) printf " 1 2 3"
    printf((f == 1) ? " 1 2\n" : " 1 2 3\n")
  }
}' > "$dir/bvh-100000-joints.bvh"

# A 10,000-deep chain of joints in skeleton JSON; the deepest has an unknown type.
awk 'BEGIN {
  n = 10000
  print "{\"format\": \"posec-skeleton\", \"version\": 1, \"joints\": ["
  print "{\"name\": \"j0\", \"type\": \"ball\", \"rotation\": \"xyz\"},"
  for (i = 1; i < n; i++)
    printf "{\"name\": \"j%d\", \"parent\": \"j%d\", \"type\": \"%s\", \"axis\": \"z\", \"offset\": [0, 1, 0]}%s\n",
           i, i - 1, (i == n - 1) ? "hindge" : "hinge", (i < n - 1) ? "," : ""
  print "]}"
}' > "$dir/skel-deep-10000.skeleton.json"

# 100,000 joints in skeleton JSON; the last names a parent that does not exist.
awk 'BEGIN {
  n = 100000
  print "{\"format\": \"posec-skeleton\", \"version\": 1, \"joints\": ["
  print "{\"name\": \"j0\", \"type\": \"free\", \"rotation\": \"xyz\"},"
  for (i = 1; i < n; i++)
    printf "{\"name\": \"j%d\", \"parent\": \"%s\", \"type\": \"ball\", \"rotation\": \"zxy\", \"offset\": [0, 1, 0]}%s\n",
           i, (i == n - 1) ? "nobody" : "j0", (i < n - 1) ? "," : ""
  print "]}"
}' > "$dir/skel-100000-joints.skeleton.json"

# Arrays nested 100,000 deep (200 kB) where a string belongs.
awk 'BEGIN {
  n = 100000
  printf "{\"format\": \"posec-skeleton\", \"version\": 1, \"name\": "
  for (i = 0; i < n; i++) printf "["
  for (i = 0; i < n; i++) printf "]"
  print ", \"joints\": [{\"name\": \"a\", \"type\": \"fixed\"}]}"
}' > "$dir/skel-nested-100000.skeleton.json"

# A pose JSON of 300,000 object rows (6 MB); the last one names an unknown DoF.
awk 'BEGIN {
  n = 300000
  print "{\"format\": \"posec-pose\", \"version\": 1, \"frames\": ["
  for (i = 0; i < n - 1; i++) printf "{\"elbow.angle\": %d, \"shoulder.rx\": %d},\n", i % 150, i % 90
  print "{\"elbow.angel\": 1}"
  print "]}"
}' > "$dir/pose-json-300000-frames.pose.json"

# A pose CSV of 1,000,000 rows (34 MB); the last row ends in a non-number (line 1000002, column 24).
awk 'BEGIN {
  n = 1000000
  print "time,shoulder.rx,shoulder.ry,shoulder.rz,elbow.angle,wrist.rx,wrist.ry"
  for (i = 0; i < n; i++) printf "%.6f,%d,-%d,%d.5,%d,0,1e-3\n", i / 100, i % 90, i % 45, i % 30, i % 150
  print "10000.000000,1,2,3,4,5,x"
}' > "$dir/pose-csv-1000000-rows.pose.csv"

# A glTF whose 10,000 nodes form one chain; the skin lists them all and then a node that does not
# exist.
awk 'BEGIN {
  n = 10000
  printf "{\"asset\": {\"version\": \"2.0\"}, \"scene\": 0, \"scenes\": [{\"nodes\": [0]}],\n\"nodes\": [\n"
  for (i = 0; i < n - 1; i++) printf "{\"name\": \"n%d\", \"translation\": [0, 1, 0], \"children\": [%d]},\n", i, i + 1
  printf "{\"name\": \"n%d\", \"translation\": [0, 1, 0]}\n],\n\"skins\": [{\"joints\": [", n - 1
  for (i = 0; i <= n; i++) printf "%s%d", (i ? ", " : ""), i
  print "]}]}"
}' > "$dir/gltf-deep-10000.gltf"

# glTF buffers whose uri posec must not follow (each error is at /buffers/0/uri): a path climbing
# out of the folder, absolute paths (a file, a device), a URL, a FIFO (reading it would block for
# ever), a directory, symlinks to a file and a device outside the folder, a file shorter than the
# buffer's byteLength of 16. The buffer holds the keyframes of an animation of the joint: its bytes
# are needed.
uri_case() {
  printf '{"asset": {"version": "2.0"}, "nodes": [{"name": "a"}], "skins": [{"joints": [0]}],
"animations": [{"samplers": [{"input": 0, "output": 1}], "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}]}],
"accessors": [{"bufferView": 0, "componentType": 5126, "count": 1, "type": "SCALAR", "min": [0], "max": [0]},
              {"bufferView": 1, "componentType": 5126, "count": 1, "type": "VEC3"}],
"bufferViews": [{"buffer": 0, "byteLength": 4}, {"buffer": 0, "byteOffset": 4, "byteLength": 12}],
"buffers": [{"byteLength": 16, "uri": "%s"}]}\n' "$2" > "$dir/$1"
}
uri_case gltf-uri-escape.gltf '../gltf-uri-escape.bin'
uri_case gltf-uri-absolute.gltf '/etc/passwd'
uri_case gltf-uri-dev-zero.gltf '/dev/zero'
uri_case gltf-uri-url.gltf 'https://example.com/x.bin'
uri_case gltf-uri-fifo.gltf 'gltf-uri-fifo.bin'
uri_case gltf-uri-directory.gltf 'gltf-uri-directory.bin'
uri_case gltf-uri-symlink-out.gltf 'gltf-uri-symlink-out.bin'
uri_case gltf-uri-symlink-zero.gltf 'gltf-uri-symlink-zero.bin'
uri_case gltf-uri-short.gltf 'gltf-uri-short.bin'
rm -rf "$dir/gltf-uri-fifo.bin" "$dir/gltf-uri-directory.bin" "$dir/gltf-uri-symlink-out.bin" \
  "$dir/gltf-uri-symlink-zero.bin"
mkfifo "$dir/gltf-uri-fifo.bin"
mkdir "$dir/gltf-uri-directory.bin"
ln -s /etc/passwd "$dir/gltf-uri-symlink-out.bin"
ln -s /dev/zero "$dir/gltf-uri-symlink-zero.bin"
printf 'abcd' > "$dir/gltf-uri-short.bin"

# A GLB whose 12-byte JSON chunk `{"asset": ,}` has a syntax error at its column 11: byte 30.
printf 'glTF\002\000\000\000\040\000\000\000\014\000\000\000JSON{"asset": ,}' > "$dir/glb-json-syntax-error.glb"
