#!/usr/bin/env bash
# oracle.three_bvh: compares posec's world positions of BVH clips with three.js's BVHLoader.
#
# usage: bash three_bvh_check.sh POSEC_BINARY SOURCE_DIR
#
# For each FILE in ${POSEC_TEST_DATA:-SOURCE_DIR/../shared/data/bvh}/*.bvh and in
# SOURCE_DIR/samples/**/*.bvh:
#   POSEC_BINARY compile FILE --bvh-position add -o - --to csv --csv positions   > a.csv
#   node three_bvh_positions.mjs FILE                                            > b.csv
#   node compare_positions.mjs --tol 1e-5 a.csv b.csv
# and prints one line per file: file, frames, joints, max |Δ| / skeleton height, ok or FAIL (with
# the reason: posec failed, three.js failed to load the file, missing rows, too large a difference).
# A file that three.js cannot load is a failure (of the oracle), never skipped: which side is right
# must then be decided from the BVH format.
#
# Ends with "N passed, N failed". Exit 0 when none failed, 1 otherwise, 77 (skipped) when node,
# tests/oracle/node_modules/three or the data folder is missing, 2 on bad usage.
# POSEC_ORACLE_KEEP=DIR keeps the CSVs and logs of every file in DIR.

set -u

if [ $# -ne 2 ]; then
  echo "usage: bash three_bvh_check.sh POSEC_BINARY SOURCE_DIR" >&2
  exit 2
fi
posec=$1
src=$(cd "$2" 2>/dev/null && pwd) || { echo "three_bvh_check: no folder $2" >&2; exit 2; }
here="$src/tests/oracle"
tol=1e-5

node=$(command -v node || command -v nodejs || true)
if [ -z "$node" ]; then
  echo "node not found: oracle.three_bvh skipped"
  exit 77
fi
if [ ! -f "$here/node_modules/three/examples/jsm/loaders/BVHLoader.js" ]; then
  echo "three.js not installed (run npm ci in tests/oracle): oracle.three_bvh skipped"
  exit 77
fi
data=${POSEC_TEST_DATA:-$src/../shared/data/bvh}
if [ ! -d "$data" ]; then
  echo "no BVH data folder $data (set POSEC_TEST_DATA): oracle.three_bvh skipped"
  exit 77
fi
data=$(cd "$data" && pwd)
if [ ! -x "$posec" ]; then
  echo "three_bvh_check: posec binary $posec is not executable" >&2
  exit 2
fi

files=()
while IFS= read -r -d '' f; do files+=("$f"); done < <(
  find "$data" -maxdepth 1 -type f -name '*.bvh' -print0 | sort -z
  [ -d "$src/samples" ] && find "$src/samples" -type f -name '*.bvh' -print0 | sort -z
)
if [ ${#files[@]} -eq 0 ]; then
  echo "three_bvh_check: no .bvh files in $data or $src/samples" >&2
  echo "0 passed, 1 failed"
  exit 1
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/posec_three_bvh.XXXXXX") || exit 2
trap 'rm -rf "$work"' EXIT
keep=${POSEC_ORACLE_KEEP:-}
[ -n "$keep" ] && mkdir -p "$keep"

# The lines of a log, indented, at most 24 of them.
indent() { sed -e 's/\r$//' -e 's/^/      /' "$1" | head -n 24; }

echo "three.js $("$node" -p 'require(process.argv[1]).version' "$here/node_modules/three/package.json" 2>/dev/null) oracle," \
     "tolerance max |posec - three| <= $tol x skeleton height, data: $data"
passed=0
failed=0
for f in "${files[@]}"; do
  case $f in
    "$data"/*) name=${f#"$data"/} ;;
    *) name=${f#"$src"/} ;;
  esac
  a="$work/a.csv" b="$work/b.csv"
  reason=""
  "$posec" compile "$f" --bvh-position add -o - --to csv --csv positions > "$a" 2> "$work/posec.err"
  prc=$?
  trusted=""
  if [ $prc -eq 2 ] && grep -q '"Frames: [0-9]*" but the file has' "$work/posec.err"; then
    # A file whose Frames: line disagrees with its motion lines: posec must reject it (as it just
    # did); three.js reads exactly the declared count. Compare those frames, read with
    # --trust-frame-data.
    trusted=$(head -n 1 "$work/posec.err")
    "$posec" compile "$f" --trust-frame-data --bvh-position add -o - --to csv --csv positions > "$a" 2> "$work/posec.err"
    prc=$?
  fi
  if [ $prc -ne 0 ]; then
    reason="posec exited $prc"
  fi
  "$node" "$here/three_bvh_positions.mjs" "$f" > "$b" 2> "$work/three.err"
  trc=$?
  if [ $trc -ne 0 ]; then
    reason="${reason:+$reason; }three.js oracle exited $trc"
  fi
  if [ -n "$trusted" ] && [ -z "$reason" ]; then
    last=$(tail -n 1 "$b" | cut -d, -f1)
    awk -F, -v last="$last" 'NR == 1 || $1 <= last' "$a" > "$a.declared" && mv "$a.declared" "$a"
    echo "    rejected by default, as it must be: ${trusted#posec: error: }"
    echo "    compared the declared frames 0..$last, read with --trust-frame-data"
  fi
  summary=""
  if [ -z "$reason" ]; then
    "$node" "$here/compare_positions.mjs" --tol "$tol" "$a" "$b" > "$work/compare.out" 2>&1
    crc=$?
    summary=$(grep '^summary: ' "$work/compare.out" | tail -n 1)
    if [ $crc -ne 0 ]; then
      if [ -z "$summary" ]; then
        reason="compare exited $crc"
      else
        missing=$(sed -n 's/.* missing=\([0-9]*\) .*/\1/p' <<< "$summary")
        [ "${missing:-0}" != 0 ] && reason="$missing (frame, joint) on one side only"
        ratio=$(sed -n 's/.* ratio=\([^ ]*\) .*/\1/p' <<< "$summary")
        if "$node" -e "process.exit(Number(process.argv[1]) <= Number(process.argv[2]) ? 0 : 1)" "$ratio" "$tol"; then :
        else reason="${reason:+$reason; }max/H above $tol"; fi
        [ -z "$reason" ] && reason="compare exited $crc"
      fi
    fi
  fi
  field() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<< "$summary"; }
  if [ -n "$summary" ]; then
    stats=$(printf 'frames %s, joints %s, max %s / H %s = %s' \
      "$(sed -n 's/^summary: frames=\([^ ]*\).*/\1/p' <<< "$summary")" "$(field joints)" \
      "$(field max)" "$(field H)" "$(field ratio)")
  else
    stats="-"
  fi
  if [ -z "$reason" ]; then
    printf '%-56s %s  ok\n' "$name" "$stats"
    passed=$((passed + 1))
  else
    printf '%-56s %s  FAIL (%s)\n' "$name" "$stats" "$reason"
    failed=$((failed + 1))
    [ $prc -ne 0 ] && { echo "    posec:"; indent "$work/posec.err"; }
    [ $trc -ne 0 ] && { echo "    three.js:"; indent "$work/three.err"; }
    [ -s "$work/compare.out" ] && { echo "    compare:"; grep -v '^summary: ' "$work/compare.out" | indent /dev/stdin; }
  fi
  # Notes that posec or the oracle gave while succeeding (warnings, names three.js truncates).
  if [ $prc -eq 0 ] && [ -s "$work/posec.err" ]; then
    echo "    posec:"; indent "$work/posec.err"
  fi
  if [ $trc -eq 0 ] && [ -s "$work/three.err" ]; then
    echo "    three.js:"; indent "$work/three.err"
  fi
  if [ -n "$keep" ]; then
    base=${name//\//_}
    cp "$a" "$keep/${base%.bvh}.posec.csv"; cp "$b" "$keep/${base%.bvh}.three.csv"
    cat "$work/posec.err" "$work/three.err" "$work/compare.out" > "$keep/${base%.bvh}.log" 2>/dev/null
  fi
  rm -f "$work/compare.out"
done

echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
