#!/usr/bin/env bash
# jacobian_vs_pinocchio.sh: posec's analytic Jacobians beside Pinocchio's computeJointJacobians on
# the same 31-joint model (cmu_12_01_walk.bvh's skeleton) in the same run, per frame.
#
#   bench/jacobian_vs_pinocchio.sh [--bench build/release/bench/posec_bench] [--posec build/release/posec]
#                                  [--bvh ../shared/data/bvh/cmu_12_01_walk.bvh]
#
# posec: BM_JacobianCompute_File (every column's world field: what computeJointJacobians fills) and
# BM_JacobianAllJoints_File (then every joint's 6 × N Jacobian) on the file's frames. Pinocchio:
# bench/peers/pinocchio_jacobians.py on the model `posec info --json` describes (free flyer root,
# spherical ZYX joints), through its Python bindings (tests/oracle/.venv, which tools/test.sh makes);
# its figures include the binding call, whose cost on a one-joint model is printed beside them.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bench=$here/../build/release/bench/posec_bench
posec=$here/../build/release/posec
bvh=$here/../../shared/data/bvh/cmu_12_01_walk.bvh
while [ $# -gt 0 ]; do
  case $1 in
    --bench) bench=${2:?}; shift 2 ;;
    --posec) posec=${2:?}; shift 2 ;;
    --bvh) bvh=${2:?}; shift 2 ;;
    -h | --help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "jacobian_vs_pinocchio.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
python=$here/../tests/oracle/.venv/bin/python
[ -x "$python" ] && "$python" -c 'import pinocchio' 2>/dev/null ||
  { echo "jacobian_vs_pinocchio.sh: no tests/oracle/.venv with pinocchio (run tools/test.sh)" >&2; exit 2; }
work=$(mktemp -d "${TMPDIR:-/tmp}/posec-jacobian.XXXXXX")
trap 'rm -rf "$work"' EXIT
"$posec" info --json "$bvh" >"$work/info.json"

POSEC_BENCH_BVH=$bvh "$bench" --benchmark_filter='BM_Jacobian(Compute|AllJoints)_File' --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true --benchmark_format=json 2>/dev/null >"$work/posec.json"
"$python" "$here/peers/pinocchio_jacobians.py" "$work/info.json" >"$work/pinocchio.txt"

"$python" - "$work/posec.json" "$work/pinocchio.txt" <<'PY'
import json, sys
posec = {b["run_name"].split("/")[0]: b["real_time"] for b in json.load(open(sys.argv[1]))["benchmarks"]
         if b.get("aggregate_name") == "median"}
lines = open(sys.argv[2]).read().split("\n")
pin = dict(line.split() for line in lines[1:] if line)
compute, every = posec["BM_JacobianCompute_File"], posec["BM_JacobianAllJoints_File"]
pc, pe = float(pin["computeJointJacobians_ns"]), float(pin["every_joint_ns"])
print(lines[0])
print(f"{'per frame':44s} {'posec ns':>10s} {'pinocchio ns':>13s} {'posec/pinocchio':>16s}")
print(f"{'every column (computeJointJacobians)':44s} {compute:10.0f} {pc:13.0f} {compute / pc:16.2f}")
print(f"{'  pinocchio without its binding call':44s} {'':10s} {pc - float(pin['binding_call_ns']):13.0f} "
      f"{compute / (pc - float(pin['binding_call_ns'])):16.2f}")
print(f"{'every joint 6xN (+ getJointJacobian each)':44s} {every:10.0f} {pe:13.0f} {every / pe:16.2f}")
print(f"binding call on a one-joint model: computeJointJacobians {pin['binding_call_ns']} ns, "
      f"getJointJacobian {pin['binding_get_ns']} ns (in the pinocchio figures)")
PY
