#!/usr/bin/env bash
# ik_vs_peers.sh: posec's IK solver beside ikpy and Pinocchio on the same problems, in the same
# run, and the rates posec sets itself as goals for IK.
#
#   bash bench/ik_vs_peers.sh [BUILD_DIR]      (default build/release; built if needed)
#
# 1. samples/arm7 (7 DoFs): IK_BENCH_TARGETS (10000) random in-limit poses (seed IK_BENCH_SEED, 1),
#    their tool positions the targets, each solved from the rest pose, position only, by posec
#    (IkSolver, tolerance 1e-6 m, and its default), ikpy (bench/peers/ikpy_arm.py; the first 1000
#    only when all would take more than 5 minutes, see there) and Pinocchio's CLIK loop
#    (bench/peers/pinocchio_clik.py). Every tool's final poses are judged alike, by Pinocchio's FK:
#    solved when within the limits and ≤ 1e-6 m from the target. Pinocchio's FK of the URDF is
#    first checked against posec's on every pose.
# 2. samples/humanoid: walk.pose.csv looped 60 times, resampled at 120 fps, compiled to world
#    matrices; hand_l, hand_r, foot_l, foot_r and head solved for position and orientation, frame
#    after frame from the one before, on one thread, in process (reading not timed).
# 3. cmu_12_01_walk.bvh (from POSEC_TEST_DATA; skipped when absent): every joint's position
#    fitted, warm start, in process; then `posec ik --init source` -j 1 against -j 2 on targets 10
#    frames ahead of each start frame, wall clock, and again less the same run's cost with targets
#    it starts on (reading, writing, measuring).
# The peers run in BUILD_DIR/bench-venv, made from bench/peers/requirements-ik.txt on first use.
# Inputs and per-solve results stay in BUILD_DIR/ik-bench, to look a failure up by its index.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bench_name=ik_vs_peers.sh
source "$here/common.sh"
case ${1:-} in -h | --help) sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;; esac
build=$(mkdir -p "${1:-$bench_root/build/release}" && cd "${1:-$bench_root/build/release}" && pwd)
seed=${IK_BENCH_SEED:-1}
count=${IK_BENCH_TARGETS:-10000}
arm=$bench_root/samples/arm7
humanoid=$bench_root/samples/humanoid
cmu=$bench_data/cmu_12_01_walk.bvh
work=$build/ik-bench
mkdir -p "$work"
rm -f "$work"/*.txt

note "building posec and posec_ik_bench in $build …"
build_posec "$build" posec posec_ik_bench >"$work/build.log" 2>&1 ||
  die "the build failed (see $work/build.log; BUILD_DIR must be configured with POSEC_BUILD_BENCH=ON)"
posec=$build/posec
ikb=$build/bench/posec_ik_bench

# The venv is remade when the pins change: a copy of them inside it says what it holds.
venv=$build/bench-venv
if ! cmp -s "$here/peers/requirements-ik.txt" "$venv/requirements-ik.txt" 2>/dev/null; then
  note "making $venv (pip install -r bench/peers/requirements-ik.txt) …"
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q --disable-pip-version-check -r "$here/peers/requirements-ik.txt" >"$work/pip.log" 2>&1 ||
    die "pip install failed (see $work/pip.log)"
  cp "$here/peers/requirements-ik.txt" "$venv/requirements-ik.txt"
fi
python=$venv/bin/python
pinpy() { "$python" "$here/peers/pinocchio_clik.py" "$@"; }

# 1. The arm.
note "arm7: $count targets (seed $seed) …"
"$ikb" targets "$arm/arm7.skeleton.json" tool "$count" "$seed" "$work/arm_targets.csv"
pinpy check "$arm/arm7.urdf" "$work/arm_targets.csv" >"$work/fk_check.txt"
note "arm7: posec …"
"$ikb" arm "$arm/arm7.skeleton.json" tool "$work/arm_targets.csv" "$work/arm_posec.csv" 1e-6 >"$work/posec_run.txt"
"$ikb" arm "$arm/arm7.skeleton.json" tool "$work/arm_targets.csv" "$work/arm_posec_default.csv" default \
  >"$work/posec_default_run.txt"
"$ikb" arm "$arm/arm7.skeleton.json" tool "$work/arm_targets.csv" "$work/arm_posec_restarts.csv" 1e-6 8 \
  >"$work/posec_restarts_run.txt"
note "arm7: Pinocchio CLIK …"
pinpy solve "$arm/arm7.urdf" "$work/arm_targets.csv" "$work/arm_pinocchio.csv" "${IK_BENCH_PIN_DT:-auto}" \
  >"$work/pinocchio_run.txt"
note "arm7: ikpy (minutes) …"
"$python" "$here/peers/ikpy_arm.py" "$arm/arm7.urdf" "$work/arm_targets.csv" "$work/arm_ikpy.csv" >"$work/ikpy_run.txt"
for tool in posec posec_default posec_restarts pinocchio ikpy; do
  pinpy score "$arm/arm7.urdf" "$work/arm_targets.csv" "$work/arm_$tool.csv" >"$work/${tool}_score.txt"
done

# 2. The humanoid: the walk looped, each loop a stride further along z (the clip ends one stride
# after it starts), so that the joins are no harder than the clip's own frame-to-frame steps.
note "humanoid: a long walk …"
awk -F, -v loops=60 'NR == 1 { print; for (i = 1; i <= NF; i++) if ($i == "hips.tz") tz = i; next }
  { rows[n++] = $0 }
  END {
    stride = 1.2
    for (k = 0; k < loops; k++) for (f = 0; f < n; f++) {
      m = split(rows[f], v, ","); v[1] = sprintf("%.10g", (k * n + f) / 30); v[tz] = sprintf("%.10g", v[tz] + k * stride)
      line = v[1]; for (i = 2; i <= m; i++) line = line "," v[i]; print line
    }
  }' "$humanoid/walk.pose.csv" >"$work/walk_loop.pose.csv"
"$posec" compile "$humanoid/humanoid.skeleton.json" "$work/walk_loop.pose.csv" --resample 120 -o "$work/walk_matrices.csv"
"$ikb" clip "$humanoid/humanoid.skeleton.json" "$work/walk_matrices.csv" hand_l,hand_r,foot_l,foot_r,head >"$work/humanoid.txt"

# 3. The CMU take.
# Best of 5 wall clocks of a command, in seconds (exit status 1, targets missed, is not an error).
wall() {
  local best= t0 t1 s
  for _ in 1 2 3 4 5; do
    t0=$(now)
    "$@" >/dev/null 2>&1 || [[ $? == 1 ]] || die "failed: $*"
    t1=$(now)
    s=$(elapsed "$t0" "$t1")
    best=$(awk -v a="$best" -v b="$s" 'BEGIN { print (a == "" || b < a) ? b : a }')
  done
  echo "$best"
}
if [[ -r $cmu ]]; then
  note "cmu_12_01_walk: fit from positions …"
  "$posec" compile "$cmu" --csv positions -o "$work/cmu_positions.csv"
  "$ikb" clip "$cmu" "$work/cmu_positions.csv" >"$work/cmu.txt"
  # Frame f starts from the take's frame f and aims at frame f + 10's positions (1/12 s on).
  "$posec" compile "$cmu" --csv positions --frames 10: -o "$work/cmu_ahead.csv"
  "$posec" compile "$cmu" --csv positions --frames :-10 -o "$work/cmu_same.csv"
  ik_cli() {  # TARGETS THREADS
    "$posec" ik "$cmu" "$1" --init source --frames :-10 -o /dev/null --to csv -j "$2"
  }
  "$posec" ik "$cmu" "$work/cmu_ahead.csv" --init source --frames :-10 -o /dev/null --to csv -j 1 \
    --report "$work/cmu_ahead_report.csv" >/dev/null 2>&1 || true
  j1=$(wall ik_cli "$work/cmu_ahead.csv" 1)
  j2=$(wall ik_cli "$work/cmu_ahead.csv" 2)
  j1_io=$(wall ik_cli "$work/cmu_same.csv" 1)
  j2_io=$(wall ik_cli "$work/cmu_same.csv" 2)
  {
    echo "j1 $j1"; echo "j2 $j2"; echo "j1_io $j1_io"; echo "j2_io $j2_io"
    echo "frames $(($(awk -F, 'NR > 1 { print $1 }' "$work/cmu_ahead.csv" | tail -1) + 1))"
    awk -F, 'NR > 1 { n++; it[$1] = $5; if ($6 != 1) m++ } END {
      for (f in it) { s += it[f]; k++ } printf "mean_iterations %.2f\nmissed %d\n", s / k, m }' "$work/cmu_ahead_report.csv"
  } >"$work/cmu_threads.txt"
else
  note "no $cmu (set POSEC_TEST_DATA): the CMU part is skipped"
fi

echo "machine: $(machine_line)"
"$python" - "$work" "$count" "$seed" <<'PY'
import os, sys
work, count, seed = sys.argv[1], int(sys.argv[2]), sys.argv[3]

def kv(name):
    path = os.path.join(work, name + ".txt")
    if not os.path.exists(path):
        return None
    return dict(line.rstrip("\n").split(" ", 1) for line in open(path) if " " in line)

fk, pin_run, ikpy_run = kv("fk_check"), kv("pinocchio_run"), kv("ikpy_run")
score = {t: kv(t + "_score") for t in ("posec", "posec_default", "posec_restarts", "pinocchio", "ikpy")}
failed = {t: set() if s["failed"] == "-" else set(map(int, s["failed"].split())) for t, s in score.items()}
own = sum(1 for line in open(os.path.join(work, "arm_posec.csv")).readlines()[1:] if float(line.split(",")[4]) <= 1e-6)
print(f"arm7: Pinocchio's FK of arm7.urdf against posec's FK of arm7.skeleton.json on {fk['fk_poses']} poses: "
      f"largest difference {fk['fk_max_difference_m']} m")
print("Pinocchio CLIK: " + ", ".join(f"{k} {v}" for k, v in pin_run.items() if k.startswith("pilot")) +
      f"; DT {pin_run['dt']} kept")
print(f"ikpy: {ikpy_run['solves']} of {count} targets ({ikpy_run['count_reason']})")
print(f"posec (tolerance 1e-6): {own} solved by posec's own FK check (evaluate_pose), "
      f"{score['posec']['solved']} by Pinocchio's")
ikpy_n = int(ikpy_run["solves"])
for peer in ("pinocchio", "ikpy"):
    only = sorted(i for i in failed["posec"] - failed[peer] if peer != "ikpy" or i < ikpy_n)
    print(f"posec fails, {peer} solves: {len(only)}" + (f" (seed {seed}, indices {' '.join(map(str, only[:20]))})" if only else ""))
    back = sorted(i for i in failed[peer] - failed["posec"] if peer != "ikpy" or i < ikpy_n)
    print(f"{peer} fails, posec solves: {len(back)}")
print()

rows = []  # (figure, value, goal, met)
def add(figure, value, goal="", met=None):
    rows.append((figure, value, goal, "" if met is None else ("yes" if met else "NO")))

add("arm7 FK agreement, Pinocchio vs posec (m)", fk["fk_max_difference_m"], "<= 1e-12",
    float(fk["fk_max_difference_m"]) <= 1e-12)
names = {"posec": "posec, tol 1e-6", "posec_default": "posec, default tol",
         "posec_restarts": "posec, tol 1e-6, 8 restarts", "pinocchio": f"Pinocchio CLIK, DT {pin_run['dt']}",
         "ikpy": "ikpy"}
for t in ("posec", "posec_default", "posec_restarts", "pinocchio", "ikpy"):
    s = score[t]
    rate = int(s["solved"]) / int(s["solves"])
    add(f"arm7 {names[t]}: solved of {s['solves']}", f"{100 * rate:.2f} %", ">= 99 %" if t.startswith("posec") else "",
        rate >= 0.99 if t.startswith("posec") else None)
    add(f"arm7 {names[t]}: median / p99 per solve", f"{float(s['median_us']):.1f} / {float(s['p99_us']):.1f} us")
posec_median = float(score["posec"]["median_us"])
for t in ("ikpy", "pinocchio"):
    add(f"arm7 {t} median / posec median", f"x {float(score[t]['median_us']) / posec_median:.1f}", "> 1 (posec faster)",
        float(score[t]["median_us"]) > posec_median)

h = kv("humanoid")
add(f"humanoid 5 effectors pos+ori, {h['frames']} frames warm: frames/s, 1 core", f"{float(h['frames_per_s']):,.0f}",
    ">= 10,000", float(h["frames_per_s"]) >= 10000)
add("humanoid: frames reached / mean iterations", f"{h['reached']}/{h['frames']} / {h['mean_iterations']}",
    "all", h["reached"] == h["frames"])
c, j = kv("cmu"), kv("cmu_threads")
if c:
    add(f"CMU {c['effectors']} position effectors, {c['frames']} frames warm: frames/s, 1 core",
        f"{float(c['frames_per_s']):,.0f}", ">= 2,000", float(c["frames_per_s"]) >= 2000)
    add("CMU warm: frames reached / mean iterations", f"{c['reached']}/{c['frames']} / {c['mean_iterations']}", "all",
        c["reached"] == c["frames"])
    j1, j2, io1, io2 = (float(j[k]) for k in ("j1", "j2", "j1_io", "j2_io"))
    frames = int(j["frames"])
    add(f"CMU CLI --init source, {frames} frames 10 ahead: -j 1 / -j 2 wall", f"{j1:.3f} / {j2:.3f} s "
        f"({frames / j1:,.0f} / {frames / j2:,.0f} frames/s)")
    add("CMU CLI: speed-up -j 2 over -j 1, wall", f"x {j1 / j2:.2f}", "close to x 2 (>= 1.8)", j1 / j2 >= 1.8)
    add("CMU CLI: speed-up, less reading/writing", f"x {(j1 - io1) / (j2 - io2):.2f}  (I/O {io1:.3f} / {io2:.3f} s)",
        "close to x 2 (>= 1.8)", (j1 - io1) / (j2 - io2) >= 1.8)
    add("CMU CLI: mean iterations / targets missed", f"{j['mean_iterations']} / {j['missed']}")
else:
    add("CMU parts", "skipped: no cmu_12_01_walk.bvh")

width = [max(len(r[i]) for r in rows + [("figure", "value", "goal", "met")]) for i in range(4)]
line = lambda r: "  ".join(str(x).ljust(w) for x, w in zip(r, width)).rstrip()
print(line(("figure", "value", "goal", "met")))
print(line(tuple("-" * w for w in width)))
for r in rows:
    print(line(r))
PY
