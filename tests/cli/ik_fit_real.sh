#!/usr/bin/env bash
# ik.fit_real: every real BVH clip fitted back from its joint positions. For each file F:
#   posec compile F --csv positions -o P.csv; posec ik F P.csv -o fit.bvh
# must exit 0, reproduce every joint's world position within 1e-6 × the skeleton's height on every
# frame (posec diff P.csv against fit.bvh's positions, at diff's default tolerance), and stay
# continuous (see below). Skipped (77) without the data.
# usage: bash ik_fit_real.sh POSEC [DATA_DIR]
set -u
posec=$1
data=${2:-${POSEC_TEST_DATA:-$(dirname "$0")/../../../shared/data/bvh}}
margin=${IK_FIT_MARGIN:-15}  # degrees
shopt -s nullglob
files=("$data"/*.bvh)
if [ ${#files[@]} -eq 0 ]; then
  echo "SKIP: no BVH files in $data (set POSEC_TEST_DATA)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0
for file in "${files[@]}"; do
  name=$(basename "$file" .bvh)
  # Frames: lines that disagree with the motion are taken as they are (a warning), as the source is.
  read_flags=(--trust-frame-data -q)
  if ! "$posec" compile "$file" "${read_flags[@]}" --csv positions -o "$work/P.csv" 2>"$work/err"; then
    echo "FAIL $name: compile: $(cat "$work/err")"; failed=1; continue
  fi
  if ! "$posec" ik "$file" "$work/P.csv" "${read_flags[@]}" -o "$work/fit.bvh" 2>"$work/err"; then
    echo "FAIL $name: ik: $(cat "$work/err")"; failed=1; continue
  fi
  "$posec" compile "$work/fit.bvh" -q --csv positions -o "$work/Q.csv" &&
    "$posec" diff "$work/P.csv" "$work/Q.csv" >"$work/diff" 2>&1
  if [ $? -ne 0 ]; then
    echo "FAIL $name: positions differ: $(head -3 "$work/diff")"; failed=1; continue
  fi
  # Continuity, joint by joint: from frame to frame no joint of the fit turns more than the same
  # joint of the source plus a margin (a flip turns 90° to 180°). It is measured on the joints'
  # rotations, not their DoFs: where positions do not show the twist about a bone, the fit keeps
  # the twist it had and the joints below make up for it, so their DoFs are not the source's.
  "$posec" compile "$file" "${read_flags[@]}" -o "$work/M.csv" &&
    "$posec" compile "$work/fit.bvh" -q -o "$work/FM.csv" || { echo "FAIL $name: compile matrices"; failed=1; continue; }
  read -r excess where < <(awk -F, -v limit=30 -f "$(dirname "$0")/ik_rotation_jumps.awk" "$work/M.csv" "$work/FM.csv")
  if awk -v e="$excess" -v m="$margin" 'BEGIN { exit !(e > m) }'; then
    echo "FAIL $name: $where turns $excess° more than in the source (margin $margin°)"; failed=1; continue
  fi
  echo "ok   $name (worst turn beyond the source's: $excess° $where)"
done
exit $failed
