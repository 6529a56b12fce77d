#!/usr/bin/env bash
# micro_old_vs_new.sh: the Google Benchmark microbenchmarks of two posec_bench binaries, OLD and NEW,
# alternating run by run in one session (OLD, NEW, OLD, NEW, …), so that the machine's noise falls
# on both alike; each benchmark keeps its best real time over the runs. Only benchmarks both binaries
# have are compared.
#
#   bench/micro_old_vs_new.sh --old OLD/posec_bench --new build/release/bench/posec_bench
#   bench/micro_old_vs_new.sh --old A --new B --reps 3 --filter '_Small'
#
# Prints one row per benchmark: old ns, new ns, new/old (< 1: NEW is faster).
set -euo pipefail

old='' new='' reps=5 filter='.' min_time=0.3
while [ $# -gt 0 ]; do
  case $1 in
    --old) old=${2:?}; shift 2 ;;
    --new) new=${2:?}; shift 2 ;;
    --reps) reps=${2:?}; shift 2 ;;
    --filter) filter=${2:?}; shift 2 ;;
    --min-time) min_time=${2:?}; shift 2 ;;
    -h | --help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "micro_old_vs_new.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[ -x "$old" ] && [ -x "$new" ] || { echo "micro_old_vs_new.sh: --old and --new must be posec_bench binaries" >&2; exit 2; }

work=$(mktemp -d "${TMPDIR:-/tmp}/posec-micro.XXXXXX")
trap 'rm -rf "$work"' EXIT
common=$(comm -12 <("$old" --benchmark_list_tests | sort) <("$new" --benchmark_list_tests | sort) | grep -E -- "$filter" || true)
[ -n "$common" ] || { echo "micro_old_vs_new.sh: no benchmark in both matches $filter" >&2; exit 2; }
regex="^($(echo "$common" | sed 's/[][().*+?^$|\\]/\\&/g' | paste -sd '|'))\$"

for ((r = 1; r <= reps; r++)); do
  for side in old new; do
    bin=$old
    [ $side = new ] && bin=$new
    echo "micro_old_vs_new.sh: $side run $r/$reps" >&2
    # JSON, not CSV: the CSV reporter refuses benchmarks whose counters differ.
    "$bin" --benchmark_filter="$regex" --benchmark_min_time="$min_time" --benchmark_format=json 2>/dev/null |
      python3 -c '
import json, sys
scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
for b in json.load(sys.stdin)["benchmarks"]:
    print(sys.argv[1], b["name"], b["real_time"] * scale[b["time_unit"]])
' $side >>"$work/times"
  done
done

echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg); best real time of $reps runs each"
printf '%-44s %12s %12s %8s\n' benchmark "old ns" "new ns" new/old
awk '{ key = $2; if (!(key in best_old)) { best_old[key] = ""; best_new[key] = "" }
       if ($1 == "old" && (best_old[key] == "" || $3 < best_old[key])) best_old[key] = $3
       if ($1 == "new" && (best_new[key] == "" || $3 < best_new[key])) best_new[key] = $3 }
     END { for (k in best_old) printf "%-44s %12.0f %12.0f %8.3f\n", k, best_old[k], best_new[k], best_new[k] / best_old[k] }' \
  "$work/times" | sort
