#!/usr/bin/env bash
# gltf_sizes.sh: the bytes of a baked GLB, and its largest world-space error, for every BVH of
# POSEC_TEST_DATA (default ../shared/data/bvh), measured in one run:
#
#   posec            posec convert IN -o full.glb (every frame of every channel that moves)
#   posec 1mm        posec convert IN -o opt.glb --optimize 1mm
#   posec 1mm cubic  … --optimize 1mm --cubic (CUBICSPLINE keys where they take fewer bytes)
#   posec 1mm q c    … --optimize 1mm --quantize-rotations 16 --compress meshopt (at most 16 bits)
#   gltfpack         gltfpack -i full.glb -o gp.glb (its defaults: 30 Hz, 12-bit rotations)
#   gltfpack -c      gltfpack -c -i full.glb -o gpc.glb (meshopt compression)
#   posec at gp err  posec … --optimize E --quantize-rotations 16 --compress meshopt, E the error
#                    measured of gltfpack -c's file (at least 0.1 mm): the two at equal error
#
# The error of each file: three.js's GLTFLoader + AnimationMixer (tests/oracle, with
# MeshoptDecoder) sampling it at every source frame time, against posec's positions of the source
# (convert --csv positions --length-unit m): the largest distance of a joint, in millimetres.
# Also the ratio of raw float32 (10 floats per joint per frame) to the bytes of posec 1mm q c, as
# ACL reports its compression: to the whole files, and to their animations alone
# (glb_animation_bytes.mjs: the views the samplers read and their JSON, without mesh, skin, nodes).
#
#   bash bench/gltf_sizes.sh [--posec build/release/posec]
#
# Needs gltfpack (Debian: gltfpack; installed with apt-get when missing and root) and node with
# tests/oracle/node_modules (npm ci in tests/oracle).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bench_name=gltf_sizes.sh
source "$here/common.sh"
posec=$bench_root/build/release/posec
while [ $# -gt 0 ]; do
  case $1 in
    --posec) posec=${2:?}; shift 2 ;;
    -h | --help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option $1" ;;
  esac
done
[[ -x $posec ]] || die "no posec at $posec"
if ! command -v gltfpack >/dev/null && [[ $(id -u) == 0 ]]; then
  apt-get install -y --no-install-recommends gltfpack >/dev/null 2>&1 || true
fi
missing=()
command -v gltfpack >/dev/null || missing+=("gltfpack (Debian: apt-get install gltfpack)")
command -v node >/dev/null || missing+=("node (Debian: apt-get install nodejs)")
[[ -f $bench_root/tests/oracle/node_modules/three/package.json ]] || missing+=("three (npm ci in tests/oracle)")
require_tools
oracle=$bench_root/tests/oracle
work=$(mktemp -d "${TMPDIR:-/tmp}/posec-gltf-sizes.XXXXXX")
trap 'rm -rf "$work"' EXIT

# FILE.glb REF.csv SPF FRAMES: the largest distance three.js finds, in millimetres.
error_mm() {
  THREE_SAMPLE_AT="$3:$4" node "$oracle/three_gltf_positions.mjs" "$1" > "$work/three.csv" 2> "$work/three.err" ||
    { echo "n/a"; return; }
  # (compare_positions fails past its 1 m tolerance, which gltfpack's files can be off by)
  { node "$oracle/compare_positions.mjs" --tol 1 "$2" "$work/three.csv" 2>/dev/null || true; } |
    sed -n 's/^summary: .* max=\([^ ]*\) .*/\1/p' | awk '{ printf "%.3f", $1 * 1000 }'
}

echo "posec: $("$posec" --version); gltfpack $(gltfpack -v 2>&1 | head -1 | sed 's/[^0-9.]*//'); $(machine_line)"
printf '%-44s %9s %9s %7s %9s %7s %9s %7s %9s %7s %9s %7s %9s %9s %7s\n' file posec "1mm" "err mm" "1mm cub" "err mm" "1mm q c" "err mm" gltfpack "err mm" "gp -c" "err mm" "posec@gp" "err mm" "raw:qc"
declare -A total=()
for bvh in "$bench_data"/*.bvh; do
  name=$(basename "$bvh" .bvh)
  trust=()
  "$posec" convert "$bvh" -o "$work/ref.csv" --csv positions --length-unit m 2>"$work/err" ||
    { grep -q -- --trust-frame-data "$work/err" && trust=(--trust-frame-data); }
  "$posec" convert "$bvh" "${trust[@]}" -o "$work/ref.csv" --csv positions --length-unit m
  "$posec" convert "$bvh" "${trust[@]}" -o "$work/full.glb"
  "$posec" convert "$bvh" "${trust[@]}" -o "$work/opt.glb" --optimize 1mm
  "$posec" convert "$bvh" "${trust[@]}" -o "$work/optc.glb" --optimize 1mm --cubic
  compressed() {
    "$posec" convert "$bvh" "${trust[@]}" -o "$1" --optimize "$2" --quantize-rotations 16 --compress meshopt
  }
  compressed "$work/optqc.glb" 1mm
  gltfpack -i "$work/full.glb" -o "$work/gp.glb" >/dev/null 2>&1
  gltfpack -c -i "$work/full.glb" -o "$work/gpc.glb" >/dev/null 2>&1
  read -r spf frames joints < <("$posec" info "$bvh" "${trust[@]}" --json |
    node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>{const j=JSON.parse(s);console.log(j.clip.frame_time, j.clip.frames, j.joint_count)})')
  raw=$((frames * joints * 40))
  gp_error=$(error_mm "$work/gpc.glb" "$work/ref.csv" "$spf" "$frames")
  compressed "$work/same.glb" "$(awk -v e="$gp_error" 'BEGIN { printf "%.6f", (e > 0.1 ? e : 0.1) / 1000 }')"
  declare -A size=()
  for f in full opt optc optqc gp gpc same; do size[$f]=$(stat -c %s "$work/$f.glb"); total[$f]=$((${total[$f]:-0} + size[$f])); done
  total[raw]=$((${total[raw]:-0} + raw))
  total[anim]=$((${total[anim]:-0} + $(node "$here/glb_animation_bytes.mjs" "$work/optqc.glb")))
  printf '%-44s %9d %9d %7s %9d %7s %9d %7s %9d %7s %9d %7s %9d %9s %7.1f\n' "$name" "${size[full]}" "${size[opt]}" \
    "$(error_mm "$work/opt.glb" "$work/ref.csv" "$spf" "$frames")" "${size[optc]}" \
    "$(error_mm "$work/optc.glb" "$work/ref.csv" "$spf" "$frames")" "${size[optqc]}" \
    "$(error_mm "$work/optqc.glb" "$work/ref.csv" "$spf" "$frames")" "${size[gp]}" \
    "$(error_mm "$work/gp.glb" "$work/ref.csv" "$spf" "$frames")" "${size[gpc]}" \
    "$gp_error" "${size[same]}" "$(error_mm "$work/same.glb" "$work/ref.csv" "$spf" "$frames")" \
    "$(awk -v r=$raw -v o="${size[optqc]}" 'BEGIN { print r / o }')"
done
printf '%-44s %9d %9d %7s %9d %7s %9d %7s %9d %7s %9d %7s %9d %9s %7.1f\n' total "${total[full]}" "${total[opt]}" "" "${total[optc]}" "" \
  "${total[optqc]}" "" "${total[gp]}" "" "${total[gpc]}" "" "${total[same]}" "" \
  "$(awk -v r="${total[raw]}" -v o="${total[optqc]}" 'BEGIN { print r / o }')"
awk -v o="${total[opt]}" -v q="${total[optqc]}" -v g="${total[gp]}" -v c="${total[gpc]}" -v r="${total[raw]}" -v e="${total[same]}" -v a="${total[anim]}" 'BEGIN {
  printf "posec 1mm / gltfpack: %.2f; posec 1mm q16 meshopt / gltfpack -c: %.2f; at gltfpack -c'"'"'s own error: %.2f; raw float32 : posec 1mm q16 meshopt = %.1f : 1 (its animations alone, %d bytes: %.1f : 1)\n", o / g, q / c, e / c, r / q, a, r / a }'
