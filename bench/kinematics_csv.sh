#!/usr/bin/env bash
# kinematics_csv.sh: `posec convert big.bvh -o out.csv --csv positions,velocity,acceleration,
# angular-velocity -j 1` on BVH clips of each size (make_large_bvh.sh: cmu_12_01_walk.bvh's motion
# repeated): MB/s of CSV written on one thread (best of --reps runs), and peak RSS, which must not
# grow with the clip.
#
#   bench/kinematics_csv.sh [--posec build/release/posec] [--sizes 10,100] [--reps 3]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
posec=$here/../build/release/posec
sizes=10,100
reps=3
quantities=positions,velocity,acceleration,angular-velocity
while [ $# -gt 0 ]; do
  case $1 in
    --posec) posec=${2:?}; shift 2 ;;
    --sizes) sizes=${2:?}; shift 2 ;;
    --reps) reps=${2:?}; shift 2 ;;
    -h | --help) sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "kinematics_csv.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
work=$(mktemp -d "${TMPDIR:-/tmp}/posec-kinematics.XXXXXX")
trap 'rm -rf "$work"' EXIT
echo "posec: $("$posec" --version); --csv $quantities -j 1; best of $reps"
printf '%-8s %10s %12s %10s %10s %10s\n' size "BVH MB" "CSV MB" seconds "MB/s" "peak MiB"
for size in ${sizes//,/ }; do
  bash "$here/make_large_bvh.sh" "$here/../../shared/data/bvh/cmu_12_01_walk.bvh" "$work/big.bvh" "$size" >/dev/null
  cat "$work/big.bvh" >/dev/null
  best='' peak=0
  for ((r = 0; r < reps; r++)); do
    start=$(date +%s.%N)
    /usr/bin/time -f '%M' -o "$work/rss" "$posec" convert "$work/big.bvh" -o "$work/out.csv" --csv "$quantities" -j 1
    end=$(date +%s.%N)
    seconds=$(echo "$end - $start" | bc -l)
    if [ -z "$best" ] || [ "$(echo "$seconds < $best" | bc -l)" = 1 ]; then best=$seconds; fi
    rss=$(cat "$work/rss")
    [ "$rss" -gt "$peak" ] && peak=$rss
    csv_bytes=$(stat -c %s "$work/out.csv")
    rm -f "$work/out.csv"
  done
  bvh_bytes=$(stat -c %s "$work/big.bvh")
  awk -v s="$size MiB" -v b="$bvh_bytes" -v c="$csv_bytes" -v t="$best" -v p="$peak" \
    'BEGIN { printf "%-8s %10.1f %12.1f %10.3f %10.0f %10.1f\n", s, b / 1e6, c / 1e6, t, c / 1e6 / t, p / 1024 }'
done
