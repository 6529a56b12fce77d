#!/usr/bin/env bash
# Fuzzes posec's readers with libFuzzer under ASan + UBSan (issue 6, "Hardening").
#
#   tools/fuzz.sh [SECONDS]      SECONDS per target, default 45
#
# For each target (fuzz_bvh, fuzz_skeleton_json, fuzz_pose_json, fuzz_pose_csv, fuzz_gltf; sources in
# tests/fuzz/) it builds a seed corpus in a temporary directory from the project's files
# (tests/fuzz/seeds.sh: samples/, tests/fixtures/, tests/malformed/, GLB and glTF files written by
# build/sanitize/posec, and the real BVH files of ${POSEC_TEST_DATA:-../shared/data/bvh} trimmed to
# 64 KB), fuzzes for SECONDS with a dictionary (tests/fuzz/dict/), one target per core at a time,
# and prints one line per target:
# executions, coverage, result. libFuzzer runs in fork mode and goes on after a finding, so one run
# reports every distinct bug it meets, not only the first. Each finding is reproduced, minimised
# (when it still fails the same way), and copied into tests/fuzz/regressions/<target>/ under a name
# that says what and where (e.g. heap-buffer-overflow.bvh_reader.cpp-212.3f2a9c1e), unless a
# regression of that same kind and place is already there; its report is printed. The ctest tests
# `fuzz.regressions.<target>` (label fuzz) then run those files.
#
# Exit status: 0 when every target passed, 1 when any had a finding, 2 when the build failed.
# Runs unattended (nothing is read from standard input; CI=true changes nothing).
#
# Environment:
#   POSEC_FUZZ_BUILD_DIR   build tree with the fuzz targets (default build/sanitize, the `sanitize`
#                          preset, configured first when missing)
#   POSEC_FUZZ_NO_BUILD=1  do not build, use what is there
#   POSEC_FUZZ_TARGETS     the targets to run, e.g. "bvh gltf" (default all five)
#   POSEC_FUZZ_CORPUS_DIR  keep the corpus that grows in DIR/<target> across runs (e.g. a CI cache)
#   POSEC_FUZZ_KEEP=1      keep the work directory (logs, corpora, raw artifacts); it is always kept
#                          when a target fails
#   POSEC_FUZZ_MINIMIZE=0  do not minimise findings
#   POSEC_FUZZ_JOBS        libFuzzer -fork=N worker processes (default 1)
#   POSEC_FUZZ_PARALLEL    targets fuzzed at the same time (default: the number of cores)
#   POSEC_TEST_DATA        directory of real BVH files (default ../shared/data/bvh beside the checkout)
set -uo pipefail
exec < /dev/null

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-45}
if ! [[ $seconds =~ ^[0-9]+$ ]] || (( seconds < 1 )); then
  echo "usage: tools/fuzz.sh [SECONDS]  (seconds per target, default 45)" >&2
  exit 2
fi
build_dir=${POSEC_FUZZ_BUILD_DIR:-$root/build/sanitize}
targets=${POSEC_FUZZ_TARGETS:-bvh skeleton_json pose_json pose_csv gltf}
data=${POSEC_TEST_DATA:-$root/../shared/data/bvh}
jobs=${POSEC_FUZZ_JOBS:-1}
max_len=65536
libfuzzer_flags=(-timeout=10 -rss_limit_mb=2048 -max_len=$max_len)

# shellcheck source=../tests/fuzz/seeds.sh
source "$root/tests/fuzz/seeds.sh"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
if [[ -z ${ASAN_SYMBOLIZER_PATH:-} ]]; then
  for s in llvm-symbolizer llvm-symbolizer-14 llvm-symbolizer-15 llvm-symbolizer-16; do
    if command -v "$s" > /dev/null; then
      export ASAN_SYMBOLIZER_PATH
      ASAN_SYMBOLIZER_PATH=$(command -v "$s")
      break
    fi
  done
fi

# --- build ---------------------------------------------------------------------------------------
if [[ ${POSEC_FUZZ_NO_BUILD:-0} != 1 ]]; then
  build_targets=(posec_cli)
  for t in $targets; do build_targets+=("fuzz_$t"); done
  if [[ ! -f $build_dir/CMakeCache.txt ]]; then
    if [[ -n ${POSEC_FUZZ_BUILD_DIR:-} ]]; then
      echo "fuzz: $build_dir is not a configured build tree" >&2
      exit 2
    fi
    (cd "$root" && cmake --preset sanitize > /dev/null) || { echo "fuzz: configuring the sanitize preset failed" >&2; exit 2; }
  fi
  if ! build_log=$(cmake --build "$build_dir" --target "${build_targets[@]}" 2>&1); then
    printf '%s\n' "$build_log" | tail -40 >&2
    echo "fuzz: the build failed" >&2
    exit 2
  fi
fi
posec_binary=$build_dir/posec

work=$(mktemp -d "${TMPDIR:-/tmp}/posec-fuzz.XXXXXX")
keep=${POSEC_FUZZ_KEEP:-0}
cleanup() {
  if [[ $keep == 1 ]]; then
    echo "fuzz: work directory kept: $work"
  else
    rm -rf -- "$work"
  fi
}
trap cleanup EXIT
trap 'echo "fuzz: interrupted" >&2; exit 130' INT TERM

# --- dictionaries: the static ones, plus the DoF names of the skeletons the pose targets use --------
dof_names() {
  local f
  for f in "$root"/samples/*/*.pose.csv; do
    head -n 1 -- "$f" | tr -d '\r' | tr ',' '\n'
  done | grep -v -x -e time -e frame -e '' | sort -u
  # The fixture skeleton's: tests/fixtures/pose/valid/*.json name them.
  grep -ho '"[A-Za-z_][A-Za-z0-9_]*\.[A-Za-z0-9_:]*"' "$root"/tests/fixtures/pose/valid/*.json 2>/dev/null |
    tr -d '"' | sort -u
}
make_dict() {
  local target=$1 out=$2 name
  case "$target" in
    bvh) cp "$root/tests/fuzz/dict/bvh.dict" "$out" ;;
    skeleton_json) cp "$root/tests/fuzz/dict/json.dict" "$out" ;;
    gltf) cp "$root/tests/fuzz/dict/gltf.dict" "$out" ;;
    pose_json|pose_csv)
      if [[ $target == pose_json ]]; then cp "$root/tests/fuzz/dict/json.dict" "$out"; else cp "$root/tests/fuzz/dict/csv.dict" "$out"; fi
      echo "# DoF names of the sample skeletons" >> "$out"
      while IFS= read -r name; do
        [[ $name =~ ^[A-Za-z0-9_.:-]+$ ]] || continue
        if [[ $target == pose_json ]]; then printf '"\\"%s\\""\n' "$name" >> "$out"; else printf '"%s"\n' "$name" >> "$out"; fi
      done < <(dof_names | sort -u)
      ;;
  esac
}

# --- findings ------------------------------------------------------------------------------------
# ub_kind LOG: UBSan's check, named as its -fsanitize= option is (float-cast-overflow, …).
ub_kind() {
  local message
  message=$(grep -m1 -oE 'runtime error: .*' "$1")
  case "$message" in
    *"outside the range of representable values"*) echo ub-float-cast-overflow ;;
    *"signed integer overflow"*) echo ub-signed-integer-overflow ;;
    *"unsigned integer overflow"*) echo ub-unsigned-integer-overflow ;;
    *"shift exponent"*|*"left shift of"*) echo ub-shift ;;
    *"division by zero"*) echo ub-division-by-zero ;;
    *"load of value"*) echo ub-invalid-value-load ;;
    *"null pointer"*) echo ub-null-pointer ;;
    *"misaligned address"*) echo ub-misaligned-access ;;
    *"out of bounds for type"*) echo ub-array-bounds ;;
    *"pointer overflow"*|*"applying non-zero offset"*|*"applying zero offset"*) echo ub-pointer-overflow ;;
    *"implicit conversion"*) echo ub-implicit-conversion ;;
    *"member call on"*|*"member access within"*|*"downcast of"*) echo ub-vptr ;;
    *"control flow integrity"*) echo ub-cfi ;;
    *"reached an unreachable"*|*"execution reached the end of a value-returning function"*) echo ub-unreachable ;;
    *) echo ub-other ;;
  esac
}

# signature LOG: "<kind> <place>" of a reproduced failure, e.g. "heap-buffer-overflow bvh_reader.cpp-212".
signature() {
  local log=$1 kind place
  kind=$(grep -m1 -oE 'ERROR: AddressSanitizer: [a-z-]+|ERROR: LeakSanitizer: detected memory leaks|runtime error: |ERROR: libFuzzer: (timeout|out-of-memory \((malloc|rss)|deadly signal|fuzz target exited)|CHECK FAILED \[[a-z-]+\]|terminate called after throwing an instance of|stack-overflow' "$log")
  case "$kind" in
    "ERROR: AddressSanitizer: "*) kind=${kind#ERROR: AddressSanitizer: } ;;
    *LeakSanitizer*) kind=leak ;;
    "runtime error: "*) kind=$(ub_kind "$log") ;;
    *timeout*) kind=timeout ;;
    *"out-of-memory (malloc"*) kind=oom-malloc ;;
    *"out-of-memory (rss"*) kind=oom-rss ;;
    *"deadly signal"*) kind=deadly-signal ;;
    *"fuzz target exited"*) kind=exit ;;
    "CHECK FAILED ["*) kind=check-${kind#CHECK FAILED [}; kind=${kind%]} ;;
    "terminate called"*) kind=uncaught-exception ;;
    "") kind=unknown ;;
  esac
  if grep -q 'terminate called after throwing' "$log"; then kind=uncaught-exception; fi
  # UBSan names the place on its report line; otherwise the first frame in posec's own sources.
  place=$(grep -m1 -oE '[A-Za-z0-9_]+\.(cpp|hpp):[0-9]+:[0-9]+: runtime error' "$log" | sed -E 's/:([0-9]+):[0-9]+: runtime error/-\1/')
  # A timeout or a growing RSS is caught wherever the loop happens to be: take the outermost frame
  # in posec's sources (the call that loops), which stays the same from one run to the next.
  local frames
  frames=$(grep -E '^ *#[0-9]+ ' "$log" | grep -oE '/(src|include/posec)/[A-Za-z0-9_/.-]+\.(cpp|hpp):[0-9]+' |
    sed -E 's|.*/||; s|:|-|')
  if [[ -z $place ]]; then
    case "$kind" in
      timeout|oom-rss) place=$(tail -n 1 <<< "$frames") ;;
      *) place=$(head -n 1 <<< "$frames") ;;
    esac
  fi
  if [[ -z $place ]]; then
    place=$(grep -E '^ *#[0-9]+ ' "$log" | grep -oE '/tests/fuzz/fuzz_[a-z_]+\.cpp:[0-9]+' | head -n 1 | sed -E 's|.*/||; s|:|-|')
  fi
  [[ -n $place ]] || place=unknown-place
  printf '%s %s\n' "$kind" "$place"
}

# reproduce BINARY FILE LOG: 0 when FILE fails again (a finding), 1 when it passes.
reproduce() {
  local binary=$1 file=$2 log=$3
  if "$binary" -runs=1 "${libfuzzer_flags[@]}" "$file" > "$log" 2>&1; then return 1; fi
  return 0
}

passed=0
failed=0
summary=()

# fuzz_run TARGET: one target's libFuzzer run, in $work/TARGET; its exit status and seconds go to
# files there for the report below.
fuzz_run() {
  local target=$1
  local binary=$build_dir/tests/fuzz/fuzz_$target
  local dir=$work/$target
  mkdir -p "$dir/artifacts" "$dir/seeds"
  [[ -x $binary ]] || return 0
  local corpus=$dir/corpus
  if [[ -n ${POSEC_FUZZ_CORPUS_DIR:-} ]]; then corpus=$POSEC_FUZZ_CORPUS_DIR/$target; fi
  mkdir -p "$corpus"
  posec_fuzz_seeds "$target" "$dir/seeds" "$root" "$posec_binary" "$data"
  make_dict "$target" "$dir/dict"

  # Past findings seed the run too: one that is not fixed yet is found again at once (and reported as
  # known), and the fixed ones are good starting points near code that was wrong once.
  local regression_seeds=()
  if [[ -d $root/tests/fuzz/regressions/$target ]]; then
    regression_seeds=("$root/tests/fuzz/regressions/$target")
  fi

  local start
  start=$(date +%s)
  (cd "$dir" && "$binary" -fork="$jobs" -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
      -max_total_time="$seconds" "${libfuzzer_flags[@]}" -dict="$dir/dict" \
      -artifact_prefix="$dir/artifacts/" -print_final_stats=1 "$corpus" "$dir/seeds" \
      "${regression_seeds[@]}") > "$dir/fuzz.log" 2>&1
  echo $? > "$dir/status"
  echo $(( $(date +%s) - start )) > "$dir/elapsed"
}

# The targets run side by side, as many at once as there are cores (POSEC_FUZZ_PARALLEL): each still
# gets a core for its SECONDS, and the whole takes a fraction of the time.
parallel=${POSEC_FUZZ_PARALLEL:-$(nproc 2>/dev/null || echo 1)}
running=0
for target in $targets; do
  if (( running >= parallel )); then
    wait -n
    running=$((running - 1))
  fi
  fuzz_run "$target" &
  running=$((running + 1))
done
wait

for target in $targets; do
  binary=$build_dir/tests/fuzz/fuzz_$target
  dir=$work/$target
  if [[ ! -x $binary ]]; then
    line="fuzz_$target: not built ($binary)"
    echo "$line"
    summary+=("$line")
    failed=$((failed + 1))
    continue
  fi
  seed_count=$(find "$dir/seeds" -type f | wc -l)
  status=$(cat "$dir/status")
  elapsed=$(cat "$dir/elapsed")
  stats=$(grep -E '^#[0-9]+: cov: ' "$dir/fuzz.log" | tail -n 1)
  execs=$(sed -nE 's/^#([0-9]+): .*/\1/p' <<< "$stats")
  cov=$(sed -nE 's/.* cov: ([0-9]+) .*/\1/p' <<< "$stats")
  ft=$(sed -nE 's/.* ft: ([0-9]+) .*/\1/p' <<< "$stats")
  corp=$(sed -nE 's/.* corp: ([0-9]+) .*/\1/p' <<< "$stats")

  # Every artifact: reproduce, sign, keep the smallest per signature.
  declare -A best=()
  declare -A best_log=()
  not_reproduced=0
  n=0
  for artifact in "$dir"/artifacts/*; do
    [[ -f $artifact ]] || continue
    case "${artifact##*/}" in slow-unit-*) continue ;; esac
    n=$((n + 1))
    log=$dir/repro.$n.log
    if ! reproduce "$binary" "$artifact" "$log"; then
      not_reproduced=$((not_reproduced + 1))
      sig="flaky ${artifact##*/}"  # the artifact's own name: crash-…, leak-…, timeout-…, oom-…
      sig=${sig%%-*}
    else
      sig=$(signature "$log")
    fi
    if [[ -z ${best[$sig]:-} ]] || (( $(wc -c < "$artifact") < $(wc -c < "${best[$sig]}") )); then
      best[$sig]=$artifact
      best_log[$sig]=$log
    fi
  done
  if (( status != 0 )) && (( n == 0 )); then
    # libFuzzer itself failed without an artifact (e.g. a crash while loading the seeds).
    best["libfuzzer-exit-$status unknown-place"]=""
    best_log["libfuzzer-exit-$status unknown-place"]=$dir/fuzz.log
  fi

  findings=()
  for sig in "${!best[@]}"; do
    kind=${sig%% *}
    place=${sig#* }
    artifact=${best[$sig]}
    log=${best_log[$sig]}
    regression_dir=$root/tests/fuzz/regressions/$target
    name=""
    known=""
    if [[ -n $artifact ]]; then
      # Minimise, keeping the same signature.
      if [[ ${POSEC_FUZZ_MINIMIZE:-1} == 1 && $kind != flaky && $kind != timeout && $kind != oom-rss ]]; then
        # libFuzzer's -minimize_crash goes on for as long as its children keep finding smaller
        # crashes (and one that wanders into a hang costs -timeout each): bound the whole of it.
        (cd "$dir" && timeout -k 5 60 "$binary" -minimize_crash=1 -max_total_time=30 -timeout=3 \
            -rss_limit_mb=2048 -max_len=$max_len -exact_artifact_path="$dir/minimized" "$artifact") \
            > "$dir/minimize.log" 2>&1
        if [[ -s $dir/minimized ]] && (( $(wc -c < "$dir/minimized") < $(wc -c < "$artifact") )) &&
           reproduce "$binary" "$dir/minimized" "$dir/minimized.log" &&
           [[ $(signature "$dir/minimized.log") == "$sig" ]]; then
          cp "$dir/minimized" "$artifact.min"
          artifact=$artifact.min
          log=$dir/minimized.log
        fi
        rm -f "$dir/minimized"
      fi
      hash=$(sha1sum < "$artifact" | cut -c1-8)
      mkdir -p "$regression_dir"
      existing=$(find "$regression_dir" -maxdepth 1 -type f -name "$kind.$place.*" -print -quit 2>/dev/null)
      if [[ -n $existing ]]; then
        known=" (known: ${existing##*/})"
        name=${existing##*/}
      else
        name=$kind.$place.$hash
        cp -- "$artifact" "$regression_dir/$name"
      fi
    fi
    findings+=("$kind at $place${name:+ -> tests/fuzz/regressions/$target/$name}$known")
    {
      echo "================ fuzz_$target: $kind at $place$known"
      if [[ -n $artifact ]]; then
        echo "input ($(wc -c < "$artifact") bytes${name:+, tests/fuzz/regressions/$target/$name}):"
        if LC_ALL=C grep -q '[^[:print:][:space:]]' "$artifact" || (( $(wc -c < "$artifact") > 2048 )); then
          head -c 512 -- "$artifact" | od -An -tx1 | head -n 32
          (( $(wc -c < "$artifact") > 512 )) && echo "  …"
        else
          sed 's/^/  | /' -- "$artifact"
          echo
        fi
      fi
      echo "report:"
      grep -v -E '^\*\*\*|^INFO: |^Running: |^Executed |^MS: |^base unit|^\s*NEW_FUNC' "$log" | head -n 80
    } >&2
  done
  unset best best_log

  result=passed
  if (( ${#findings[@]} > 0 )); then
    result="FAILED: ${#findings[@]} finding(s): $(IFS=';'; echo "${findings[*]}" | sed 's/;/; /g')"
    failed=$((failed + 1))
    keep=1
  else
    passed=$((passed + 1))
  fi
  line="fuzz_$target: ${execs:-0} execs in ${elapsed}s, cov ${cov:-?}, ft ${ft:-?}, corpus ${corp:-?} (from $seed_count seeds): $result"
  echo "$line"
  summary+=("$line")
done

echo "$passed passed, $failed failed"
(( failed == 0 ))
