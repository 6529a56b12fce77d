#!/usr/bin/env bash
# oracle.ik_closed_form: "reached" means reached as an independent FK sees it.
#
# usage: bash ik_closed_form_check.sh POSEC_BINARY SOURCE_DIR
#
# posec's own FK is what `posec ik` iterates on, so its "reached" cannot be checked with it: every
# solved pose is put through closed_form_fk.py (written without the C++ sources) and compared by
# ik_residuals.py with the targets, with the ORIGINAL skeleton JSON (not the one posec writes beside
# the poses, which could carry a mistake of its own):
#   1. position targets of every joint (`posec compile --csv positions`) of the arm, humanoid and
#      showcase sample clips and of random in-limit poses of arm7: exit 0, every joint of every frame
#      within 1e-6 x H (H: the targets' first frame's largest extent along one axis), every DoF
#      within its limits;
#   2. position + orientation targets (the matrices CSV) of a few effectors of each: the same, and
#      the rotation within 1e-6 rad (10x posec's default angle tolerance);
#   3. an unreachable target for a planar two-link arm: exit 1, and the pose and tip at the
#      analytic closest point.
# One line per case, "N passed, N failed" last. Exit 0 none failed, 1 some did, 77 (skipped) when
# python3 is missing, 2 on bad usage. POSEC_ORACLE_KEEP=DIR keeps every file in DIR.

set -u

if [ $# -ne 2 ]; then
  echo "usage: bash ik_closed_form_check.sh POSEC_BINARY SOURCE_DIR" >&2
  exit 2
fi
posec=$1
src=$(cd "$2" 2>/dev/null && pwd) || { echo "ik_closed_form_check: no folder $2" >&2; exit 2; }
here="$src/tests/oracle"
samples="$src/samples"
python=$(command -v python3 || true)
if [ -z "$python" ]; then
  echo "python3 not found: oracle.ik_closed_form skipped"
  exit 77
fi
if [ ! -x "$posec" ]; then
  echo "ik_closed_form_check: posec binary $posec is not executable" >&2
  exit 2
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/posec_ik_oracle.XXXXXX") || exit 2
keep=${POSEC_ORACLE_KEEP:-}
trap '[ -n "$keep" ] && mkdir -p "$keep" && cp -r "$work"/. "$keep"/; rm -rf "$work"' EXIT

indent() { sed -e 's/^/      /' "$1" | head -n 24; }
passed=0
failed=0
report() {  # NAME RESULT-LINE REASON…
  if [ -z "$3" ]; then
    printf '%-34s %s  ok\n' "$1" "$2"; passed=$((passed + 1))
  else
    printf '%-34s %s  FAIL (%s)\n' "$1" "$2" "$3"; failed=$((failed + 1))
  fi
}

# NAME EXPECTED_IK_EXIT SKELETON TARGETS EXPECTED FK_FLAG RESIDUAL_ARGS -- IK_ARGS…
# Solves TARGETS, runs the closed-form FK on the solved poses, compares with EXPECTED (the targets
# themselves, unless they cannot be reached).
solve_and_check() {
  local name=$1 want=$2 skel=$3 targets=$4 expected=$5 fkflag=$6 resid=$7
  shift 8
  local d="$work/$name" reason="" line="-"
  mkdir -p "$d"
  "$posec" ik "$skel" "$targets" -o "$d/out.skeleton.json" --poses "$d/solved.pose.csv" \
    --report "$d/report.csv" "$@" > "$d/ik.out" 2> "$d/ik.err"
  local rc=$?
  [ $rc -ne "$want" ] && reason="posec ik exited $rc, $want expected"
  if [ -s "$d/solved.pose.csv" ]; then
    # shellcheck disable=SC2086  # fkflag and resid are lists of words
    if "$python" "$here/closed_form_fk.py" "$skel" "$d/solved.pose.csv" $fkflag > "$d/actual.csv" 2> "$d/fk.err"; then
      # shellcheck disable=SC2086
      line=$("$python" "$here/ik_residuals.py" "$skel" "$d/solved.pose.csv" "$expected" "$d/actual.csv" \
               $resid 2> "$d/resid.err")
      local vrc=$?
      [ $vrc -ne 0 ] && reason="${reason:+$reason; }residuals exited $vrc"
    else
      reason="${reason:+$reason; }closed_form_fk.py failed"
    fi
  else
    reason="${reason:+$reason; }no solved poses"
  fi
  report "$name" "$(head -n 1 <<< "$line")" "$reason"
  if [ -n "$reason" ]; then
    tail -n +2 <<< "$line" | sed 's/^/    /'
    for f in ik.err fk.err resid.err; do
      [ -s "$d/$f" ] && { echo "    ${f%.err}:"; indent "$d/$f"; }
    done
  fi
}

# Targets made from a clip by posec compile: positions (every joint) and matrices.
targets() {  # NAME SKELETON POSE
  "$posec" compile "$2" "$3" --csv positions -o "$work/$1.P.csv" 2> "$work/$1.compile.err" &&
    "$posec" compile "$2" "$3" -o "$work/$1.M.csv" 2>> "$work/$1.compile.err" ||
    { report "$1 (targets)" "-" "posec compile failed"; indent "$work/$1.compile.err"; return 1; }
}

# arm7: random poses within 90 % of the limits (fixed seed, so a failure reproduces): no sample clip,
# and poses far apart are what a solver starting from the frame before finds hardest.
"$python" - "$samples/arm7/arm7.skeleton.json" > "$work/arm7.pose.csv" <<'EOF'
import json, random, sys
rnd = random.Random(20240607)
joints = json.load(open(sys.argv[1]))["joints"]
dofs = [(j["name"] + ".angle", j["limits"]["angle"]) for j in joints if j["type"] == "hinge"]
print("frame," + ",".join(n for n, _ in dofs))
for f in range(8):
    print(f"{f}," + ",".join(repr(0.9 * rnd.uniform(lo, hi)) for _, (lo, hi) in dofs))
EOF

# NAME SKELETON POSE EFFECTORS (the ones with orientation targets, case 2)
cases=(
  "arm|$samples/arm/arm.skeleton.json|$samples/arm/wave.pose.csv|hand"
  "humanoid|$samples/humanoid/humanoid.skeleton.json|$samples/humanoid/walk.pose.csv|hand_l,hand_r,foot_l,foot_r,head"
  "showcase|$samples/showcase/showcase.skeleton.json|$samples/showcase/sweep.pose.csv|drill,table"
  "arm7|$samples/arm7/arm7.skeleton.json|$work/arm7.pose.csv|tool"
)
# showcase: drill (quaternion ball + screw) and table (planar under prismatic + translation) are
# the effectors whose world matrices are rotations; the joints below stretch carry its scales and
# shears, where "the orientation" is not defined (their positions are in case 1).

echo "closed_form_fk.py oracle ($("$python" --version 2>&1)), tolerance 1e-6 x H, 1e-6 rad"
for c in "${cases[@]}"; do
  IFS='|' read -r name skel pose eff <<< "$c"
  targets "$name" "$skel" "$pose" || continue
  solve_and_check "$name.positions" 0 "$skel" "$work/$name.P.csv" "$work/$name.P.csv" --positions \
    "--tol 1e-6" --
  solve_and_check "$name.orientations" 0 "$skel" "$work/$name.M.csv" "$work/$name.M.csv" "" \
    "--tol 1e-6 --angle-tol 1e-6 --joints $eff" -- --effectors "$eff"
done

# 3. Unreachable: the tip's target (5, 5, 0) is 7.07 m away, the reach 2 cos 5° (elbow at its 10°
# limit, the longest the arm gets); the closest point is there along 45°, so shoulder = 45° - 5°.
# The solver must stop there, at the limit, not clamp after the fact somewhere else.
cat > "$work/planar2.skeleton.json" <<'EOF'
{
  "format": "posec-skeleton", "version": 1, "name": "planar2",
  "units": {"length": "m", "angle": "deg"},
  "joints": [
    {"name": "shoulder", "type": "hinge", "axis": "z"},
    {"name": "elbow", "parent": "shoulder", "type": "hinge", "axis": "z", "offset": [1, 0, 0],
     "limits": {"angle": [10, 150]}, "rest": {"angle": 20}},
    {"name": "tip", "parent": "elbow", "type": "fixed", "offset": [1, 0, 0]}
  ]
}
EOF
printf 'frame,time,joint,x,y,z\n0,0,tip,5,5,0\n' > "$work/planar2.target.csv"
"$python" -c 'import math
r = 2 * math.cos(math.radians(5)) / math.sqrt(2)
print("frame,time,joint,x,y,z"); print(f"0,0,tip,{r!r},{r!r},0")' > "$work/planar2.closest.csv"
# The 1e-5° on the angles is about 3.5e-7 m at the tip: hence --height 2 (the reach) with 1e-6.
solve_and_check planar2.unreachable 1 "$work/planar2.skeleton.json" "$work/planar2.target.csv" \
  "$work/planar2.closest.csv" --positions \
  "--height 2 --tol 1e-6 --joints tip --expect shoulder.angle=40 --expect elbow.angle=10 --dof-tol 1e-5" \
  -- --effectors tip
echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
