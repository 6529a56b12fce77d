#!/usr/bin/env bash
# paired_vs_assimp.sh: BVH → GLB by assimp and by posec in pairs, one right after the other, on the
# same large BVH, so that each ratio is measured while the shared machine is in one state. Reports
# every pair's times and ratio, then the median ratio of the pairs, the median of each tool's
# times, and each tool's peak memory.
#
#   bench/paired_vs_assimp.sh                        # 5 pairs on a made ≥ 100 MiB BVH, posec -j 2
#   bench/paired_vs_assimp.sh --input big.bvh --pairs 9 --jobs 1
#
# The input is make_large_bvh.sh's (cmu_12_01_walk.bvh's motion repeated) unless --input names one.
# Each run is `/usr/bin/time -v` around `assimp export BIG out.glb -f glb2` or `posec convert BIG -o
# out.glb -j J`, in a fresh output folder (both write a new file, so neither pays for replacing an
# old one); wall time from `date` around it, peak memory its "Maximum resident set size".
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bench_name=paired_vs_assimp.sh
# shellcheck source=bench/common.sh
source "$here/common.sh"
root=$bench_root

pairs=5 jobs=$(nproc) size_mb=100 input=${POSEC_BENCH_BVH:-} posec=${POSEC:-$root/build/release/posec}
while (($#)); do
  case $1 in
    --pairs) pairs=${2:?}; shift 2 ;;
    --jobs) jobs=${2:?}; shift 2 ;;
    --size) size_mb=${2:?}; shift 2 ;;
    --input) input=${2:?}; shift 2 ;;
    --posec) posec=${2:?}; shift 2 ;;
    -h | --help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option '$1'" ;;
  esac
done
require_counts pairs jobs size_mb
[[ -x $posec ]] || die "no posec at $posec (--posec BIN; cmake --build --preset release)"
command -v assimp >/dev/null || die "assimp is not installed (sudo apt-get install assimp-utils)"
[[ -x /usr/bin/time ]] || die "/usr/bin/time is not installed (Debian package: time)"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/posec_paired.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
file=$(large_input "$input" "$tmp/big.bvh" "$size_mb")
warm "$file"

run() {  # LABEL CMD… → prints "wall rss_kb"
  rm -rf "$tmp/out" && mkdir "$tmp/out"
  local t0 t1
  t0=$(now)
  (cd "$tmp/out" && /usr/bin/time -v -o "$tmp/time.txt" "$@" >/dev/null 2>"$tmp/err.txt") ||
    { tail -5 "$tmp/err.txt" >&2; die "$1 failed"; }
  t1=$(now)
  [[ $(head -c 4 "$tmp/out/out.glb") == glTF ]] || die "$1 wrote no GLB"
  echo "$(elapsed "$t0" "$t1") $(time_rss_kb "$tmp/time.txt")"
}

printf 'input: %s (%s bytes); machine: %s; posec -j %s; %s\n' "$(basename "$file")" "$(stat -L -c %s "$file")" \
  "$(machine_line)" "$jobs" "$(date -u +%Y-%m-%d)"
printf '%-5s %10s %10s %8s\n' pair "assimp s" "posec s" ratio
results=()
for ((p = 1; p <= pairs; p++)); do
  read -r a_wall a_rss < <(run assimp export "$file" out.glb -f glb2)
  read -r p_wall p_rss < <(run "$posec" convert "$file" -o out.glb -j "$jobs")
  results+=("$a_wall $a_rss $p_wall $p_rss")
  awk -v p="$p" -v a="$a_wall" -v b="$p_wall" 'BEGIN { printf "%-5d %10.3f %10.3f %7.1fx\n", p, a, b, a / b }'
done
printf '%s\n' "${results[@]}" | awk '
  function median(v, n,   i, j, t) {
    for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (v[j] < v[i]) { t = v[i]; v[i] = v[j]; v[j] = t }
    return n % 2 ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2
  }
  { n++; a[n] = $1; p[n] = $3; r[n] = $1 / $3; if ($2 > am) am = $2; if ($4 > pm) pm = $4 }
  END {
    printf "median of the pairs: %.1fx (assimp %.3f s, posec %.3f s, medians of each)\n", median(r, n), median(a, n), median(p, n)
    printf "peak memory: assimp %.0f MB, posec %.0f MB (%.3fx)\n", am * 1024 / 1e6, pm * 1024 / 1e6, pm / am
  }'
