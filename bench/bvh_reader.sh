#!/usr/bin/env bash
# bvh_reader.sh: BVH reader throughput on a large real file, beside the time `cat` takes for it.
#
#   bench/bvh_reader.sh            # makes a ≥ 100 MiB BVH from cmu_12_01_walk.bvh in a temp dir
#   POSEC_BENCH_BVH=big.bvh bench/bvh_reader.sh    # or measures an existing file
#
# Steps: builds posec and posec_bench in build/release if needed (cmake --preset release-tests); makes the
# input with make_large_bvh.sh (or takes $POSEC_BENCH_BVH); warms the page cache; times
# `cat FILE > /dev/null` (best of 3); runs posec_bench's large-file benchmarks (read_bvh on the text
# in memory, and FK over its clip on one thread; best of 3 repetitions, from the JSON output); times
# `posec convert FILE -o OUT.bvh` end to end with /usr/bin/time -v for its peak memory; prints a
# table. It installs nothing: missing tools are named with the Debian package that has them.
#
# Environment: POSEC_BENCH_BVH (input to reuse), POSEC_TEST_DATA (folder of real BVH files, default
# ../shared/data/bvh beside the repository), POSEC_BENCH_SRC (the clip to repeat, default
# cmu_12_01_walk.bvh there), POSEC_BENCH_MIN_MB (default 100), POSEC_BUILD_DIR (default
# build/release), POSEC_BENCH_REPETITIONS (default 3).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
build=${POSEC_BUILD_DIR:-$root/build/release}
reps=${POSEC_BENCH_REPETITIONS:-3}
min_mb=${POSEC_BENCH_MIN_MB:-100}

bench_name=bvh_reader.sh
# shellcheck source=bench/common.sh
source "$here/common.sh"

# --- what must be installed (nothing is installed here) ---------------------------------------
missing=()
[[ -x /usr/bin/time ]] || missing+=("/usr/bin/time (Debian package: time)")
command -v cmake >/dev/null || missing+=("cmake (Debian package: cmake)")
command -v ninja >/dev/null || missing+=("ninja (Debian package: ninja-build)")
if command -v jq >/dev/null; then
  json_tool=jq
elif command -v python3 >/dev/null; then
  json_tool=python3
else
  missing+=("jq (Debian package: jq) or python3, to read the benchmark's JSON")
fi
if ! compgen -G "/usr/lib/*/cmake/benchmark/benchmarkConfig.cmake" >/dev/null &&
   ! compgen -G "/usr/lib/cmake/benchmark/benchmarkConfig.cmake" >/dev/null &&
   ! compgen -G "/usr/local/lib*/cmake/benchmark/benchmarkConfig.cmake" >/dev/null &&
   [[ ! -x $build/bench/posec_bench ]]; then
  missing+=("Google Benchmark (Debian package: libbenchmark-dev)")
fi
require_tools "e.g. sudo apt-get install libbenchmark-dev time jq"

# --- build ------------------------------------------------------------------------------------
if [[ -f $build/build.ninja ]] && ! grep -q 'posec_bench' "$build/build.ninja"; then
  die "$build is configured without bench/ (configure it with -DPOSEC_BUILD_BENCH=ON)"
fi
build_posec "$build" posec_bench posec_cli >/dev/null ||
  die "build failed: cmake --build $build --target posec_bench posec_cli"
bench=$build/bench/posec_bench
posec=$build/posec

# --- input ------------------------------------------------------------------------------------
tmp=$(mktemp -d "${TMPDIR:-/tmp}/posec_bvh_bench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
file=$(make_input "$tmp/large.bvh" "$min_mb")
bytes=$(stat -L -c %s "$file")

# --- cat, from the page cache -----------------------------------------------------------------
warm "$file"
cat_s=
for _ in 1 2 3; do
  t0=$(now); cat "$file" >/dev/null; t1=$(now)
  cat_s=$(awk -v a="$t0" -v b="$t1" -v best="$cat_s" 'BEGIN { d = b - a; if (best == "" || d < best) best = d; printf "%.6f", best }')
done

# --- posec_bench: read_bvh and FK on the file -------------------------------------------------
echo "bvh_reader.sh: posec_bench on $file ($reps repetitions)…" >&2
POSEC_BENCH_BVH=$file "$bench" --benchmark_filter='_File' --benchmark_repetitions="$reps" \
  --benchmark_out="$tmp/bench.json" --benchmark_out_format=json >"$tmp/bench.txt" 2>&1 ||
  { cat "$tmp/bench.txt" >&2; die "posec_bench failed"; }
if grep -q 'ERROR OCCURRED' "$tmp/bench.txt"; then cat "$tmp/bench.txt" >&2; die "posec_bench reported an error"; fi

# Best (lowest) real time in seconds of the plain repetitions of one benchmark, and a counter of it.
best() {  # NAME FIELD
  if [[ $json_tool == jq ]]; then
    jq -r --arg name "$1" --arg field "$2" '
      [.benchmarks[] | select(.run_name == $name and .run_type == "iteration")]
      | min_by(.real_time) | if $field == "seconds" then
          .real_time * ({"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1}[.time_unit]) else .[$field] end' \
      "$tmp/bench.json"
  else
    python3 - "$tmp/bench.json" "$1" "$2" <<'PY'
import json, sys
runs = [b for b in json.load(open(sys.argv[1]))["benchmarks"]
        if b["run_name"] == sys.argv[2] and b["run_type"] == "iteration"]
b = min(runs, key=lambda b: b["real_time"])
scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1}[b["time_unit"]]
print(b["real_time"] * scale if sys.argv[3] == "seconds" else b[sys.argv[3]])
PY
  fi
}
read_s=$(best BM_ReadBvh_File/real_time seconds)
frames=$(best BM_ReadBvh_File/real_time frames)
channels=$(best BM_ReadBvh_File/real_time channels)
fk_ns=$(best BM_EvaluateClip_File/real_time ns_per_joint_frame)
fk_joints=$(best BM_EvaluateClip_File/real_time joints)

# --- posec convert, end to end ----------------------------------------------------------------
echo "bvh_reader.sh: posec convert …" >&2
convert_ok=yes
/usr/bin/time -v -o "$tmp/time.txt" "$posec" convert "$file" -o "$tmp/out.bvh" -j 1 \
  >"$tmp/convert.txt" 2>&1 || convert_ok=no
if [[ $convert_ok == yes ]]; then
  rss_kb=$(time_rss_kb "$tmp/time.txt")
  convert_s=$(time_wall_s "$tmp/time.txt")
  out_bytes=$(stat -c %s "$tmp/out.bvh")
else
  sed 's/^/  /' "$tmp/convert.txt" >&2
fi

# --- table ------------------------------------------------------------------------------------
awk -v bytes="$bytes" -v cat_s="$cat_s" -v read_s="$read_s" -v frames="$frames" -v channels="$channels" \
    -v fk_ns="$fk_ns" -v fk_joints="$fk_joints" -v ok="$convert_ok" -v rss_kb="${rss_kb:-0}" \
    -v convert_s="${convert_s:-0}" -v out_bytes="${out_bytes:-0}" -v file="$file" 'BEGIN {
  mb = bytes / 1e6
  printf "\nBVH reader on %s\n", file
  printf "  %-44s %12.1f  (%d frames x %d channels)\n", "file size (MB, 10^6 bytes)", mb, frames, channels
  printf "  %-44s %12.2f\n", "cat FILE > /dev/null, warm cache (ms, best of 3)", cat_s * 1e3
  printf "  %-44s %12.1f\n", "cat throughput (MB/s)", mb / cat_s
  printf "  %-44s %12.2f\n", "read_bvh, text in memory (ms, best)", read_s * 1e3
  printf "  %-44s %12.1f\n", "read_bvh throughput (MB/s)", mb / read_s
  printf "  %-44s %12.4f  (read_bvh takes %.1fx cat)\n", "ratio cat / read_bvh time", cat_s / read_s, read_s / cat_s
  printf "  %-44s %12.1f  (%d joints incl. End Sites)\n", "FK, 1 thread (ns per joint per frame)", fk_ns, fk_joints
  if (ok == "yes") {
    printf "  %-44s %12.2f  (%.1f MB/s of input)\n", "posec convert FILE -o OUT.bvh -j 1 (s)", convert_s, mb / convert_s
    printf "  %-44s %12.1f  (%.2fx the file; motion array %.1f MB)\n", "posec convert peak RSS (MB)", rss_kb * 1024 / 1e6,
           rss_kb * 1024 / bytes, frames * channels * 8 / 1e6
  } else {
    printf "  %-44s %12s\n", "posec convert", "FAILED"
  }
  printf "\n"
}'
