#!/usr/bin/env bash
# ctest `fuzz.regressions.<name>`: runs a fuzz target once over its seed corpus (tests/fuzz/seeds.sh:
# the project's samples and fixtures, GLB/glTF written by posec, the real BVH files when present) and
# once over each file of tests/fuzz/regressions/<name>/ (libFuzzer runs each file named on its command
# line once, without fuzzing), so that every past finding stays fixed.
#
#   run_regressions.sh FUZZ_BINARY NAME SOURCE_DIR [POSEC_BINARY]
#
# Exit status 0 when every input passes, 1 otherwise (each failing input is named, with its report).
set -uo pipefail
exec < /dev/null

binary=$1 name=$2 source_dir=$3 posec=${4:-}
data=${POSEC_TEST_DATA:-$source_dir/../shared/data/bvh}
# shellcheck source=seeds.sh
source "$source_dir/tests/fuzz/seeds.sh"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
flags=(-runs=1 -max_len=65536 -timeout=10 -rss_limit_mb=2048)

work=$(mktemp -d)
trap 'rm -rf -- "$work"' EXIT

posec_fuzz_seeds "$name" "$work/seeds" "$source_dir" "$posec" "$data"
failed=0

mapfile -d '' seeds < <(find "$work/seeds" -type f -print0 | sort -z)
if (( ${#seeds[@]} > 0 )); then
  if "$binary" "${flags[@]}" "${seeds[@]}" > "$work/seeds.log" 2>&1; then
    echo "seeds: ${#seeds[@]} inputs passed"
  else
    echo "seeds: FAILED (one of ${#seeds[@]} inputs):"
    cat "$work/seeds.log"
    failed=1
  fi
fi

shopt -s nullglob
count=0
for file in "$source_dir/tests/fuzz/regressions/$name"/*; do
  [[ -f $file ]] || continue
  case "${file##*/}" in README*|.gitkeep) continue ;; esac
  count=$((count + 1))
  if "$binary" "${flags[@]}" "$file" > "$work/one.log" 2>&1; then
    echo "regression ${file##*/}: passed"
  else
    echo "regression ${file##*/}: FAILED"
    grep -v '^\*\*\*\|^INFO: \|^Running: \|^Executed ' "$work/one.log" | head -60
    failed=1
  fi
done
echo "$name: $count regression inputs, ${#seeds[@]} seeds: $([[ $failed == 0 ]] && echo passed || echo FAILED)"
exit "$failed"
