#!/usr/bin/env bash
# pictures.sh: `posec render` end to end on cmu_12_01_walk.bvh (31 joints; from POSEC_TEST_DATA,
# skipped when absent): the 10×10 contact sheet at 1600×1600 as PNG, SVG and PDF, one frame with
# labels, an overlay of 40 frames with trails, and samples/humanoid's boxes as a mesh; best and
# median wall clock of --reps runs each, against the goal of 0.3 s for the PNG sheet. The skinning
# kernel's rate is posec_bench's (bench/skin_bench.cpp: BM_SkinVertices*).
#
#   bash bench/pictures.sh [--posec build/release/posec] [--reps 5]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bench_name=pictures.sh
source "$here/common.sh"
posec=$bench_root/build/release/posec
reps=5
while [ $# -gt 0 ]; do
  case $1 in
    --posec) posec=${2:?}; shift 2 ;;
    --reps) reps=${2:?}; shift 2 ;;
    -h | --help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option $1" ;;
  esac
done
[[ -x $posec ]] || die "no posec at $posec (build it: cmake --preset release && cmake --build --preset release)"
clip=$bench_data/cmu_12_01_walk.bvh
[[ -r $clip ]] || { note "skipped: $clip is absent (set POSEC_TEST_DATA)"; exit 0; }
work=$(mktemp -d "${TMPDIR:-/tmp}/posec-pictures.XXXXXX")
trap 'rm -rf "$work"' EXIT
warm "$clip"
humanoid=$bench_root/samples/humanoid

# NAME OUTPUT ARGS…: best and median of $reps runs.
measure() {
  local name=$1 out=$2; shift 2
  local times=()
  for ((r = 0; r < reps; r++)); do
    local t0 t1
    t0=$(now)
    "$posec" render "$@" -o "$work/$out" 2>"$work/err.txt" || die "$name failed: $(cat "$work/err.txt")"
    t1=$(now)
    times+=("$(elapsed "$t0" "$t1")")
  done
  printf '%s\n' "${times[@]}" | sort -n | awk -v name="$name" -v bytes="$(stat -c %s "$work/$out")" '
    { t[NR] = $1 } END { printf "%-34s %8.3f %8.3f %10d\n", name, t[1], t[int((NR + 1) / 2)], bytes }'
}

echo "posec: $("$posec" --version); $(machine_line); best and median of $reps runs"
printf '%-34s %8s %8s %10s\n' case "best s" "median s" bytes
measure "sheet 10x10 1600x1600 PNG" sheet.png "$clip" --sheet 10x10 --size 1600x1600
measure "sheet 10x10 1600x1600 SVG" sheet.svg "$clip" --sheet 10x10 --size 1600x1600
measure "sheet 10x10 1600x1600 PDF" sheet.pdf "$clip" --sheet 10x10 --size 1600x1600
measure "one frame, labels, 800x800 PNG" frame.png "$clip" --frame 120 --labels
measure "overlay 40 frames + trails PNG" overlay.png "$clip" --frames 0:400:10 --trail LeftFoot,RightFoot
measure "humanoid boxes sheet 4x4 PNG" boxes.png "$humanoid/humanoid.skeleton.json" "$humanoid/walk.pose.csv" \
  --mesh boxes --sheet 4x4 --size 1600x1600
