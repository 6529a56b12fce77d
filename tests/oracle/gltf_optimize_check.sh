#!/usr/bin/env bash
# oracle.gltf_optimize: proves `--optimize TOL` with tools no one in this project wrote. For every
# BVH of ${POSEC_TEST_DATA:-SOURCE_DIR/../shared/data/bvh} and TOL = 0.1 mm, 1 mm and 1 cm, 1 mm
# with --cubic (CUBICSPLINE keys where they take fewer bytes), and 1 mm with --quantize-rotations
# 16, with and without --compress meshopt (meshopt's QUATERNION and EXPONENTIAL filters; three.js
# decoding with its MeshoptDecoder), and with --quantize-rotations 12 --compress meshopt:
#
#   ref     posec convert IN --csv positions --length-unit m: every joint's world position at every
#           source frame, from the source itself (not from a glTF)
#   write   posec convert IN -o TOL.glb --optimize TOL [--cubic | --quantize-rotations B [--compress meshopt]]
#   valid   the Khronos glTF-Validator (validate_gltf.mjs): 0 errors and 0 warnings
#   three   three.js's GLTFLoader + AnimationMixer (three_gltf_positions.mjs) sampling the file at
#           every source frame time (THREE_SAMPLE_AT), compared with ref by compare_positions.mjs:
#           the largest distance must be at most TOL (plus 2e-6 m for float32 keys)
#   diff    posec diff ref.csv TOL.glb --pos-tol TOL (positions, at the source's frame times) says same
#
# Where quantised rotations alone cannot stay within TOL (a giant skeleton's), posec stores those
# tracks finer (shorts, floats) and the file must still hold. Only where meshopt's rounding of the
# translations alone passes TOL may posec refuse, and it must then write nothing.
# One line per input and tolerance (bytes of the unreduced and the reduced GLB, the largest
# distance three.js measured), then "N passed, N failed". Exit 0 when none failed, 1 otherwise, 77
# (skipped) when node, tests/oracle/node_modules or the data folder is missing, 2 on bad usage.
#
# usage: bash gltf_optimize_check.sh POSEC_BINARY SOURCE_DIR
set -u
if [ $# -ne 2 ]; then
  echo "usage: bash gltf_optimize_check.sh POSEC_BINARY SOURCE_DIR" >&2
  exit 2
fi
posec=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
src=$(cd "$2" 2>/dev/null && pwd) || { echo "gltf_optimize_check: no folder $2" >&2; exit 2; }
here="$src/tests/oracle"
node=$(command -v node || command -v nodejs || true)
[ -n "$node" ] || { echo "node not found: oracle.gltf_optimize skipped"; exit 77; }
for m in three/examples/jsm/loaders/GLTFLoader.js gltf-validator/package.json; do
  [ -f "$here/node_modules/$m" ] || { echo "node_modules/$m missing (npm ci in tests/oracle): skipped"; exit 77; }
done
data=${POSEC_TEST_DATA:-$src/../shared/data/bvh}
[ -d "$data" ] || { echo "no BVH data folder $data (set POSEC_TEST_DATA): oracle.gltf_optimize skipped"; exit 77; }
work=$(mktemp -d "${TMPDIR:-/tmp}/posec_optimize.XXXXXX") || exit 2
trap 'rm -rf "$work"' EXIT

passed=0
failed=0
for bvh in "$data"/*.bvh; do
  name=$(basename "$bvh")
  dir="$work/${name%.bvh}"
  mkdir -p "$dir"
  # A BVH whose Frames: line disagrees with its motion lines is read as its lines say.
  trust=()
  if ! "$posec" convert "$bvh" -o "$dir/ref.csv" --csv positions --length-unit m 2> "$dir/ref.err" &&
     grep -q -- --trust-frame-data "$dir/ref.err"; then
    trust=(--trust-frame-data)
  fi
  if ! "$posec" convert "$bvh" "${trust[@]}" -o "$dir/ref.csv" --csv positions --length-unit m 2> "$dir/ref.err" ||
     ! "$posec" convert "$bvh" "${trust[@]}" -o "$dir/full.glb" 2> "$dir/full.err"; then
    echo "FAIL $name: posec cannot convert it: $(head -c 300 "$dir/ref.err" "$dir/full.err")"
    failed=$((failed + 1))
    continue
  fi
  read -r spf frames < <("$posec" info "$bvh" "${trust[@]}" --json |
    "$node" -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>{const c=JSON.parse(s).clip;console.log(c.frame_time, c.frames)})')
  for run in 0.0001 0.001 0.01 0.001-cubic 0.001-q16 0.001-q16-meshopt 0.001-q12-meshopt; do
    tol=${run%%-*}
    extra=()
    case $run in *-cubic) extra+=(--cubic) ;; esac
    case $run in *-q16*) extra+=(--quantize-rotations 16) ;; esac
    case $run in *-q12*) extra+=(--quantize-rotations 12) ;; esac
    case $run in *-meshopt) extra+=(--compress meshopt) ;; esac
    out="$dir/$run.glb"
    why=""
    if ! "$posec" convert "$bvh" "${trust[@]}" -o "$out" --optimize "$tol" "${extra[@]}" 2> "$dir/$tol.err"; then
      if grep -q "the rounded translations alone put joint" "$dir/$tol.err" && [ ! -e "$out" ]; then
        # The bound cannot be met with rounded translations: refusing, with nothing written, is right.
        echo "ok   $name at $tol m ${extra[*]}: refused, as it must be: $(sed 's/^posec: error: //' "$dir/$tol.err")"
        passed=$((passed + 1))
        continue
      fi
      why="posec --optimize failed: $(head -c 300 "$dir/$tol.err")"
    elif ! (cd "$dir" && "$node" "$here/validate_gltf.mjs" --max-messages 20 "$run.glb") > "$dir/$tol.valid" 2>&1; then
      why="the validator: $(head -c 600 "$dir/$tol.valid")"
    elif ! THREE_SAMPLE_AT="$spf:$frames" "$node" "$here/three_gltf_positions.mjs" "$out" > "$dir/$tol.three.csv" 2> "$dir/$tol.three.err"; then
      why="three.js: $(head -c 300 "$dir/$tol.three.err")"
    else
      "$node" "$here/compare_positions.mjs" --tol 1 "$dir/ref.csv" "$dir/$tol.three.csv" > "$dir/$tol.cmp" 2>&1
      max=$(sed -n 's/^summary: .* max=\([^ ]*\) .*/\1/p' "$dir/$tol.cmp")
      missing=$(sed -n 's/^summary: .* missing=\([^ ]*\) .*/\1/p' "$dir/$tol.cmp")
      if [ -z "$max" ] || [ "$missing" != 0 ] || ! awk -v m="$max" -v t="$tol" 'BEGIN { exit !(m <= t + 2e-6) }'; then
        why="three.js is off by ${max:-?} m (missing rows: ${missing:-?}): $(tail -3 "$dir/$tol.cmp")"
      elif ! "$posec" diff "$dir/ref.csv" "$out" --units-a m --pos-tol "$tol" > "$dir/$tol.diff" 2>&1; then
        why="posec diff: $(head -3 "$dir/$tol.diff")"
      fi
    fi
    if [ -n "$why" ]; then
      echo "FAIL $name at $tol m${extra[*]:+ ${extra[*]}}: $why"
      failed=$((failed + 1))
    else
      printf 'ok   %-46s %6s m %-25s %8d -> %8d bytes  three.js max %s m\n' "$name" "$tol" "${extra[*]:-}" \
        "$(stat -c %s "$dir/full.glb")" "$(stat -c %s "$out")" "$max"
      passed=$((passed + 1))
    fi
  done
done
echo "$passed passed, $failed failed"
[ "$failed" = 0 ]
