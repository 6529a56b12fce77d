#!/usr/bin/env bash
# read_scaling.sh: the BVH reader on 1 and 2 threads, beside what two cores of this machine give at
# that moment. Each round runs BM_ReadBvh_File on 1 thread, then on 2, then two 1-thread runs at
# once in two processes (which share nothing, so their slowdown is the machine's: a virtual
# machine's two cores may share one physical core, or its host may be busy). Reports per round
# the 2-thread speedup and the machine's capacity (2 × alone / at once), then their medians, and
# the ratio of the fastest runs of each.
#
#   bench/read_scaling.sh                      # 9 rounds on a made ≥ 100 MiB BVH
#   bench/read_scaling.sh --input big.bvh --rounds 15
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bench_name=read_scaling.sh
# shellcheck source=bench/common.sh
source "$here/common.sh"
root=$bench_root

rounds=9 size_mb=100 input=${POSEC_BENCH_BVH:-} bench=${POSEC_BENCH:-$root/build/release/bench/posec_bench}
while (($#)); do
  case $1 in
    --rounds) rounds=${2:?}; shift 2 ;;
    --size) size_mb=${2:?}; shift 2 ;;
    --input) input=${2:?}; shift 2 ;;
    --bench) bench=${2:?}; shift 2 ;;
    -h | --help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option '$1'" ;;
  esac
done
require_counts rounds size_mb
[[ -x $bench ]] || die "no posec_bench at $bench (--bench BIN; cmake --build --preset release-tests)"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/posec_scaling.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
file=$(large_input "$input" "$tmp/big.bvh" "$size_mb")
warm "$file"

ms() {  # THREADS → the benchmark's real time per read, in ms
  POSEC_BENCH_BVH=$file "$bench" --benchmark_filter="ReadBvh_File/threads:$1/" --benchmark_min_time=1 2>/dev/null |
    awk '/real_time/ { print $2; exit }'
}

printf 'input: %s (%s bytes); machine: %s; %s\n' "$(basename "$file")" "$(stat -L -c %s "$file")" "$(machine_line)" \
  "$(date -u +%Y-%m-%d)"
printf '%-6s %9s %9s %14s %8s %9s\n' round "1 thr ms" "2 thr ms" "2 procs ms" speedup capacity
results=()
for ((r = 1; r <= rounds; r++)); do
  one=$(ms 1)
  two=$(ms 2)
  ms 1 >"$tmp/a" & ms 1 >"$tmp/b"; wait
  both=$(sort -n "$tmp/a" "$tmp/b" | tail -1)
  results+=("$one $two $both")
  awk -v r="$r" -v a="$one" -v b="$two" -v c="$both" \
    'BEGIN { printf "%-6d %9.1f %9.1f %14.1f %7.2fx %8.2fx\n", r, a, b, c, a / b, 2 * a / c }'
done
printf '%s\n' "${results[@]}" | awk '
  function median(v, n,   i, j, t) {
    for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (v[j] < v[i]) { t = v[i]; v[i] = v[j]; v[j] = t }
    return n % 2 ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2
  }
  { n++; s[n] = $1 / $2; c[n] = 2 * $1 / $3; if (n == 1 || $1 < m1) m1 = $1; if (n == 1 || $2 < m2) m2 = $2 }
  END {
    printf "median of the rounds: speedup %.2fx, capacity %.2fx\n", median(s, n), median(c, n)
    printf "fastest runs: 1 thread %.1f ms, 2 threads %.1f ms (%.2fx)\n", m1, m2, m1 / m2
  }'
