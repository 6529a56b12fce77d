#!/usr/bin/env bash
# optimize_time.sh: what keyframe reduction costs on a large BVH. Each round converts the same file
# to GLB three ways, one after the other:
#
#   plain      posec convert IN -o plain.glb
#   1mm        posec convert IN -o opt.glb --optimize 1mm
#   1mm q c    posec convert IN -o optqc.glb --optimize 1mm --quantize-rotations 16 --compress meshopt
#
# under /usr/bin/time -v, and reports per round each wall time and its ratio to the plain
# conversion of the same round; then the medians of the times and of the ratios, the peak memory
# (largest over the rounds) and the output sizes. The reduction's own time is the ratio less one.
#
#   bench/optimize_time.sh                     # 5 rounds on a made ≥ 100 MiB BVH
#   bench/optimize_time.sh --input big.bvh --rounds 7 [--posec build/release/posec]
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bench_name=optimize_time.sh
# shellcheck source=bench/common.sh
source "$here/common.sh"

rounds=5 size_mb=100 input=${POSEC_BENCH_BVH:-} posec=$bench_root/build/release/posec
while (($#)); do
  case $1 in
    --rounds) rounds=${2:?}; shift 2 ;;
    --size) size_mb=${2:?}; shift 2 ;;
    --input) input=${2:?}; shift 2 ;;
    --posec) posec=${2:?}; shift 2 ;;
    -h | --help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option '$1'" ;;
  esac
done
require_counts rounds size_mb
[[ -x $posec ]] || die "no posec at $posec (--posec BIN)"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/posec_optimize_time.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
file=$(large_input "$input" "$tmp/big.bvh" "$size_mb")
warm "$file"

names=(plain 1mm "1mm q c")
args=("" "--optimize 1mm" "--optimize 1mm --quantize-rotations 16 --compress meshopt")
outs=(plain.glb opt.glb optqc.glb)
declare -a times=() ratios=() rss=(0 0 0)
echo "posec: $("$posec" --version); $(machine_line); $(du -m "$file" | cut -f1) MB input"
for ((r = 1; r <= rounds; r++)); do
  line="round $r:"
  for k in 0 1 2; do
    # shellcheck disable=SC2086  # the options split into words
    /usr/bin/time -v -o "$tmp/time" "$posec" convert "$file" -o "$tmp/${outs[k]}" ${args[k]} 2>/dev/null ||
      die "posec convert ${args[k]} failed"
    t=$(time_wall_s "$tmp/time")
    m=$(time_rss_kb "$tmp/time")
    ((m > rss[k])) && rss[k]=$m
    times[k]+="$t "
    if [[ $k == 0 ]]; then
      plain=$t
      # /usr/bin/time counts wall time in hundredths: a ratio to a plain conversion under that
      # would divide by nothing.
      awk -v b="$plain" 'BEGIN { exit !(b < 0.01) }' &&
        die "the plain conversion took under 0.01 s, too short to take ratios to: use a larger input (--size MB, or --input FILE)"
    fi
    ratio=$(awk -v a="$t" -v b="$plain" 'BEGIN { printf "%.2f", a / b }')
    ratios[k]+="$ratio "
    line+=" ${names[k]} ${t} s (${ratio}×)"
  done
  echo "$line"
done
median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
for k in 0 1 2; do
  printf '%-8s median %6.2f s  ratio %5.2f×  peak %4d MB  output %s bytes\n' "${names[k]}" \
    "$(median <<<"${times[k]}")" "$(median <<<"${ratios[k]}")" $((rss[k] / 1024)) "$(stat -c %s "$tmp/${outs[k]}")"
done
