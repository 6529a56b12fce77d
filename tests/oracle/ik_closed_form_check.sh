#!/usr/bin/env bash
# oracle.ik_closed_form: "reached" means reached as an independent FK sees it.
#
# usage: bash ik_closed_form_check.sh POSEC_BINARY SOURCE_DIR
#
# posec's own FK is what `posec ik` iterates on, so its "reached" cannot be checked with it: every
# solved pose is put through closed_form_fk.py (written without the C++ sources) and compared by
# ik_residuals.py with the targets, with the ORIGINAL skeleton JSON (not the one posec writes beside
# the poses, which could carry a mistake of its own):
#   1. position targets of every joint (`posec compile --csv positions`) of the arm and humanoid
#      sample clips, of the showcase's sweep (every joint type) with frames put between its
#      keyframes, and of a random walk of in-limit poses of arm7: exit 0, every joint of every
#      frame within 1e-6 x H (H: the largest extent of the targets' first frame along one axis,
#      not the diagonal), every DoF within its limits, no NaN, and posec's report agreeing;
#   2. position + orientation targets (the matrices CSV) of a few effectors of each: the same, and
#      the rotation within 1e-6 rad (10x posec's default angle tolerance);
#   1, 2 again on the sweep's keyframes and on independent random arm7 poses, where posec may stop
#      at a local minimum (exit 1): only what its report calls reached must be, and its residuals
#      must be the oracle's;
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
  if [ "$want" = any ]; then
    [ $rc -gt 1 ] && reason="posec ik exited $rc"
  elif [ $rc -ne "$want" ]; then
    reason="posec ik exited $rc, $want expected"
  fi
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

# Clips a solver started from the frame before can be asked to reach. Measured (KKT, numerically):
# between frames far apart, posec stops where only DoFs held at their limits still push outwards,
# a constrained local minimum, not a failure: on the showcase's sweep keyframes (frames 3-5) and on
# independent random poses of arm7 (its shoulder yaw at -2.96 on the other branch of yaw ± pi).
# So each such clip comes twice: as is, where only what posec calls reached is held to the bounds
# ("reached"), and made smooth, where every target must be reached (exit 0).
"$python" - "$here" "$samples" "$work" <<'EOF2' || { echo "ik_closed_form_check: making poses failed" >&2; exit 1; }
import math, random, sys
here, samples, work = sys.argv[1:]
sys.path.insert(0, here)
import closed_form_fk as cf

def write(skel, frames, path):
    """frames in closed_form_fk's internal units (radians), written in the skeleton's."""
    deg = skel.angle_unit == "deg"
    with open(path, "w") as f:
        f.write("frame," + ",".join(p[0] for p in skel.phi) + "\n")
        for fi, phi in enumerate(frames):
            f.write(f"{fi}," + ",".join(repr(math.degrees(x) if deg and p[3] == cf.ANGLE else x)
                                        for p, x in zip(skel.phi, phi)) + "\n")

# The sweep with 3 frames between keyframes, its quaternions renormalised.
skel = cf.Skeleton(f"{samples}/showcase/showcase.skeleton.json")
keys = cf.read_pose_csv(skel, f"{samples}/showcase/sweep.pose.csv", 30).frames
frames = [[x + s / 4 * (y - x) for x, y in zip(a, b)] for a, b in zip(keys, keys[1:]) for s in range(4)]
for phi in frames + [keys[-1]]:
    for j in skel.joints:
        for q in j.quats:
            ks = [skel.phi_index[j.name + "." + c] for c in q]
            n = math.sqrt(sum(phi[k] ** 2 for k in ks))
            for k in ks:
                phi[k] /= n
write(skel, frames + [keys[-1]], f"{work}/sweep4.pose.csv")

# arm7: 8 independent poses within 90 % of the limits (all of the form [-a, b]), and a random walk
# within them (0.15 rad steps, reflected) from the rest pose. A fixed seed, so a failure reproduces.
skel = cf.Skeleton(f"{samples}/arm7/arm7.skeleton.json")
rnd = random.Random(20240607)
lims = [skel.joints[ji].limits[d] for _, ji, d, _ in skel.phi]
write(skel, [[0.9 * rnd.uniform(lo, hi) for lo, hi in lims] for _ in range(8)], f"{work}/arm7far.pose.csv")
phi, walk = skel.rest_frame(), []
for _ in range(24):
    phi = [x + rnd.gauss(0, 0.15) for x in phi]
    phi = [min(max(x, 2 * 0.9 * lo - x), 2 * 0.9 * hi - x) for x, (lo, hi) in zip(phi, lims)]
    walk.append(phi)
write(skel, walk, f"{work}/arm7walk.pose.csv")
EOF2

# NAME|SKELETON|POSE|EFFECTORS WITH ORIENTATION TARGETS (case 2)|EXPECTED (0 or reached)
# showcase: drill (quaternion ball + screw) is rigid; tip is below every scale, volume, shear and
# custom channel, so its 3x3 is no rotation: its orientation is its polar factor (ik_residuals.py).
cases=(
  "arm|$samples/arm/arm.skeleton.json|$samples/arm/wave.pose.csv|hand|0"
  "humanoid|$samples/humanoid/humanoid.skeleton.json|$samples/humanoid/walk.pose.csv|hand_l,hand_r,foot_l,foot_r,head|0"
  "showcase|$samples/showcase/showcase.skeleton.json|$work/sweep4.pose.csv|drill,tip|0"
  "showcase.keys|$samples/showcase/showcase.skeleton.json|$samples/showcase/sweep.pose.csv|drill,tip|reached"
  "arm7|$samples/arm7/arm7.skeleton.json|$work/arm7walk.pose.csv|tool|0"
  "arm7.far|$samples/arm7/arm7.skeleton.json|$work/arm7far.pose.csv|tool|reached"
)

echo "closed_form_fk.py oracle ($("$python" --version 2>&1)), tolerance 1e-6 x H, 1e-6 rad"
for c in "${cases[@]}"; do
  IFS='|' read -r name skel pose eff expect <<< "$c"
  targets "$name" "$skel" "$pose" || continue
  rc=0 only=""
  [ "$expect" = reached ] && rc=any only=--reached-only
  solve_and_check "$name.positions" $rc "$skel" "$work/$name.P.csv" "$work/$name.P.csv" --positions \
    "--tol 1e-6 --report $work/$name.positions/report.csv $only" --
  solve_and_check "$name.orientations" $rc "$skel" "$work/$name.M.csv" "$work/$name.M.csv" "" \
    "--tol 1e-6 --angle-tol 1e-6 --joints $eff --report $work/$name.orientations/report.csv $only" \
    -- --effectors "$eff"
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
