# shellcheck shell=bash disable=SC2034,SC2154  # assimp_note is read, and missing set, by the callers
# common.sh: what the bench/ scripts share. Sourced, not run:
#
#   here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
#   bench_name=compare.sh; source "$here/common.sh"
#
# Sets bench_here (this folder) and bench_root (the repository), and defines:
#   die MESSAGE / note MESSAGE      error (exit 2) / remark on stderr, prefixed with $bench_name
#   now                             seconds since the epoch, with nanoseconds
#   elapsed T0 T1                   T1 - T0, 4 decimals
#   require_tools [HINT]            exit 3 naming every entry of the array `missing` (if any)
#   time_rss_kb FILE                "Maximum resident set size" of a /usr/bin/time -v report, in KiB
#   time_wall_s FILE                its wall clock, in seconds (10 ms resolution)
#   build_posec DIR TARGET…         configure DIR with the release preset if it is not, then build
#                                   (the build's output goes to stdout: redirect it)
#   make_input OUT MIN_MB           $POSEC_BENCH_BVH if set (prints it), else a ≥ MIN_MB MiB BVH
#                                   made by make_large_bvh.sh from $POSEC_BENCH_SRC at OUT (prints OUT)
#   warm FILE                       read FILE twice, so that runs start from the page cache
#   large_input GIVEN OUT MIN_MB    GIVEN if not empty (an --input), else a ≥ MIN_MB MiB BVH made
#                                   by make_large_bvh.sh at OUT; prints which
#   require_counts VAR…             exit 2 unless each variable holds a positive whole number,
#                                   naming its option (--VAR, a _mb suffix dropped)
#   ensure_assimp                   install assimp-utils with apt-get when missing and root; sets
#                                   assimp_note to why assimp is not there (empty when it is)
#   machine_line                    "CPU model, N cores, M GiB RAM"
# and bench_data: the folder of real BVH files (POSEC_TEST_DATA, default ../shared/data/bvh beside
# the repository).

bench_here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bench_root=$(cd "$bench_here/.." && pwd)
bench_name=${bench_name:-bench}
bench_data=${POSEC_TEST_DATA:-$bench_root/../shared/data/bvh}

die() { echo "$bench_name: $*" >&2; exit 2; }
note() { echo "$bench_name: $*" >&2; }
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.4f", b - a }'; }

require_tools() {  # [HINT]
  ((${#missing[@]})) || return 0
  echo "$bench_name: missing; install, then rerun:" >&2
  printf '  %s\n' "${missing[@]}" >&2
  [[ -z ${1:-} ]] || echo "  $1" >&2
  exit 3
}

time_rss_kb() { awk -F: '/Maximum resident set size/ { gsub(/ /, "", $2); print $2 }' "$1"; }
time_wall_s() {
  awk '/Elapsed \(wall clock\)/ { n = split($NF, p, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + p[i]; print s }' "$1"
}

build_posec() {  # DIR TARGET…
  local dir=$1; shift
  if [[ ! -f $dir/build.ninja ]]; then
    (cd "$bench_root" && cmake --preset release-tests -B "$dir" >/dev/null) || return 1
  fi
  cmake --build "$dir" --target "$@"
}

make_input() {  # OUT MIN_MB
  if [[ -n ${POSEC_BENCH_BVH:-} ]]; then
    [[ -r $POSEC_BENCH_BVH ]] || die "POSEC_BENCH_BVH: cannot read $POSEC_BENCH_BVH"
    echo "$POSEC_BENCH_BVH"
  else
    "$bench_here/make_large_bvh.sh" "${POSEC_BENCH_SRC:-$bench_data/cmu_12_01_walk.bvh}" "$1" "$2" >&2 ||
      die "could not make the input"
    echo "$1"
  fi
}

warm() { cat "$1" >/dev/null; cat "$1" >/dev/null; }

large_input() {  # GIVEN OUT MIN_MB
  if [[ -n $1 ]]; then echo "$1"; else POSEC_BENCH_BVH='' make_input "$2" "$3" >/dev/null; echo "$2"; fi
}

require_counts() {  # VAR…
  local v
  for v in "$@"; do [[ ${!v} =~ ^[1-9][0-9]*$ ]] || die "--${v%_mb} must be a positive whole number"; done
}

ensure_assimp() {
  assimp_note=
  if ! command -v assimp >/dev/null; then
    if [[ $(id -u) == 0 ]] && command -v apt-get >/dev/null; then
      note "assimp missing: apt-get install assimp-utils …"
      if ! DEBIAN_FRONTEND=noninteractive apt-get install -y -qq assimp-utils >/dev/null 2>&1; then
        DEBIAN_FRONTEND=noninteractive apt-get update -qq >/dev/null 2>&1 || true
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq assimp-utils >/dev/null 2>&1 || true
      fi
    fi
    command -v assimp >/dev/null ||
      assimp_note="assimp not installed (Debian package assimp-utils: sudo apt-get install assimp-utils)"
  fi
}

machine_line() {
  local cpu mem
  cpu=$(sed -n 's/^model name[[:space:]]*:[[:space:]]*//p' /proc/cpuinfo 2>/dev/null | head -1)
  mem=$(awk '/^MemTotal:/ { printf "%.1f GiB RAM", $2 / 1048576 }' /proc/meminfo 2>/dev/null)
  echo "${cpu:-unknown CPU}, $(nproc) cores, ${mem:-? RAM}"
}
