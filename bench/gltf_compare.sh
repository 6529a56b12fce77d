#!/usr/bin/env bash
# gltf_compare.sh: BVH → glTF end to end, posec beside assimp, on the same large real BVH.
#
#   bench/gltf_compare.sh                    # ≥ 100 MiB BVH made from cmu_12_01_walk.bvh in a temp dir
#   MIN_MB=10 bench/gltf_compare.sh          # a quick run on a ≥ 10 MiB file
#   POSEC_BENCH_BVH=big.bvh bench/gltf_compare.sh      # or an existing file
#   POSEC_BENCH_PROFILE_MB=5 bench/gltf_compare.sh     # also: where posec's GLB time goes (perf)
#
# Steps: builds posec (cmake --build build/release --target posec_cli) and checks that it writes
# GLB (`posec compile samples/arm/arm.skeleton.json -o x.glb`), polling for POSEC_BENCH_WAIT seconds
# if it does not yet; makes the input with make_large_bvh.sh (or takes $POSEC_BENCH_BVH) and warms the
# page cache; then for each output form (GLB, and .gltf with an external .bin) times
#   posec convert FILE -o out.glb -j J          for each J in POSEC_BENCH_THREADS
#   assimp export FILE out.glb -f glb2           (resp. out.gltf -f gltf2)
# under /usr/bin/time -v (peak RSS) with a timeout, best wall time of POSEC_BENCH_REPETITIONS runs;
# checks each tool's last output (structure: GLB header, buffers, keyframe count = the BVH's frames;
# and the Khronos glTF-Validator from tests/oracle/node_modules when installed) and prints a table:
# tool, wall time, peak memory, output size, and posec's time and memory ratios against assimp on the
# same output form. assimp (Debian package assimp-utils) is installed with apt-get when missing and
# run as root; otherwise the script says what to install and measures posec alone.
#
# Wall time is taken with `date +%s.%N` around /usr/bin/time (it includes the ~1 ms that time and
# timeout add, the same for both tools); /usr/bin/time's own figure has only 10 ms resolution.
#
# Environment:
#   POSEC_BENCH_BVH          input to reuse (else one is made)
#   POSEC_TEST_DATA          folder of real BVH files (default ../shared/data/bvh beside the repository)
#   POSEC_BENCH_SRC          clip to repeat (default cmu_12_01_walk.bvh there)
#   MIN_MB | POSEC_BENCH_MIN_MB     size of the made input in MiB (default 100)
#   TIMEOUT | POSEC_BENCH_TIMEOUT   seconds per run before it is killed and reported TIMEOUT (default 900)
#   POSEC_BENCH_REPETITIONS  runs per row, best wall time kept, largest peak RSS kept (default 3)
#   POSEC_BENCH_FORMATS      output forms to compare: "glb gltf" (default), or one of them
#   POSEC_BENCH_THREADS      posec -j values, one row each (default "0 1"; 0 = one thread per core)
#   POSEC_BENCH_VALIDATE     1 (default): check each output; 0: skip the checks
#   POSEC_BENCH_WAIT         seconds to poll (rebuilding) for posec's GLB writer (default 0)
#   POSEC_BENCH_BUILD        1 (default): build posec first; 0: use the binary as it is
#   POSEC_BENCH_PROFILE_MB   N > 0: also perf-record `posec convert` to GLB on an N MiB file and print
#                            the hottest symbols (needs perf: Debian linux-perf); default 0 (off)
#   POSEC_BUILD_DIR          default build/release
#   POSEC_BENCH_KEEP         a directory: keep the input and the last outputs there
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
build=${POSEC_BUILD_DIR:-$root/build/release}
posec=$build/posec
reps=${POSEC_BENCH_REPETITIONS:-3}
min_mb=${MIN_MB:-${POSEC_BENCH_MIN_MB:-100}}
timeout_s=${TIMEOUT:-${POSEC_BENCH_TIMEOUT:-900}}
formats=${POSEC_BENCH_FORMATS:-glb gltf}
threads=${POSEC_BENCH_THREADS:-0 1}
validate=${POSEC_BENCH_VALIDATE:-1}
wait_s=${POSEC_BENCH_WAIT:-0}
do_build=${POSEC_BENCH_BUILD:-1}
profile_mb=${POSEC_BENCH_PROFILE_MB:-0}
oracle=$root/tests/oracle

bench_name=gltf_compare.sh
# shellcheck source=bench/common.sh
source "$here/common.sh"
[[ $reps =~ ^[1-9][0-9]*$ ]] || die "POSEC_BENCH_REPETITIONS must be a positive whole number"
[[ $timeout_s =~ ^[1-9][0-9]*$ ]] || die "TIMEOUT must be a positive whole number of seconds"
[[ $profile_mb =~ ^[0-9]+$ ]] || die "POSEC_BENCH_PROFILE_MB must be a whole number"
for f in $formats; do [[ $f == glb || $f == gltf ]] || die "POSEC_BENCH_FORMATS: '$f' is not glb or gltf"; done
for j in $threads; do [[ $j =~ ^[0-9]+$ ]] || die "POSEC_BENCH_THREADS: '$j' is not a whole number"; done

# --- what must be installed -------------------------------------------------------------------
missing=()
[[ -x /usr/bin/time ]] || missing+=("/usr/bin/time (Debian package: time)")
command -v timeout >/dev/null || missing+=("timeout (Debian package: coreutils)")
command -v python3 >/dev/null || missing+=("python3 (Debian package: python3), to check the outputs")
if ((do_build)); then
  command -v cmake >/dev/null || missing+=("cmake (Debian package: cmake)")
  command -v ninja >/dev/null || missing+=("ninja (Debian package: ninja-build)")
fi
require_tools ""

ensure_assimp
[[ -z $assimp_note ]] || assimp_note+="; posec measured alone"
[[ -n $assimp_note ]] && note "$assimp_note"

# --- build, and wait for the GLB writer --------------------------------------------------------
tmp=$(mktemp -d "${TMPDIR:-/tmp}/posec_gltf_bench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

build_if_asked() {
  ((do_build)) || return 0
  build_posec "$build" posec_cli >"$tmp/build.txt" 2>&1
}
writes_glb() {
  [[ -x $posec ]] && "$posec" compile "$root/samples/arm/arm.skeleton.json" -o "$tmp/probe.glb" \
    >"$tmp/probe.txt" 2>&1 && [[ -s $tmp/probe.glb ]]
}
deadline=$(($(date +%s) + wait_s))
while :; do
  built=yes
  build_if_asked || built=no
  if [[ $built == yes ]] && writes_glb; then break; fi
  if (($(date +%s) >= deadline)); then
    if [[ $built == no ]]; then
      sed 's/^/  /' "$tmp/build.txt" | tail -20 >&2
      die "build failed: cmake --build $build --target posec_cli"
    fi
    sed 's/^/  /' "$tmp/probe.txt" >&2
    die "$posec does not write GLB yet (set POSEC_BENCH_WAIT=SECONDS to poll for it)"
  fi
  note "posec does not build or write GLB yet; retrying in 30 s …"
  sleep 30
done
posec_version=$("$posec" --version 2>/dev/null | head -1 || echo "?")

# --- input ------------------------------------------------------------------------------------
file=$(make_input "$tmp/large.bvh" "$min_mb")
bytes=$(stat -L -c %s "$file")
bvh_frames=$(grep -m1 -a -E '^[[:space:]]*Frames:' "$file" | tr -dc '0-9')
bvh_frame_time=$(grep -m1 -a -E '^[[:space:]]*Frame[[:space:]]+Time:' "$file" | sed -E 's/.*Time:[[:space:]]*//' | tr -d '\r')
warm "$file"
load_before=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo "?")

# --- checks of an output ------------------------------------------------------------------------
cat >"$tmp/inspect.py" <<'PY'
# inspect.py FILE FRAMES FRAME_TIME: one line "key=value …" about a GLB or .gltf (and its buffers).
import json, os, struct, sys
path, frames, frame_time = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
odd = []
try:
    with open(path, "rb") as f:
        data = f.read()
    bin_chunk = None
    if data[:4] == b"glTF":
        magic, version, length = struct.unpack_from("<III", data, 0)
        if version != 2: odd.append(f"GLB version {version}")
        if length != len(data): odd.append(f"GLB length {length} != file size {len(data)}")
        jlen, jtype = struct.unpack_from("<II", data, 12)
        if jtype != 0x4E4F534A: odd.append("first chunk is not JSON")
        doc = json.loads(data[20:20 + jlen])
        off = 20 + jlen
        if off + 8 <= len(data):
            blen, btype = struct.unpack_from("<II", data, off)
            bin_chunk = blen
    else:
        doc = json.loads(data)
    buffers = doc.get("buffers", [])
    for i, b in enumerate(buffers):
        uri = b.get("uri")
        if uri is None:
            if i != 0 or bin_chunk is None: odd.append(f"buffer {i} has no uri and no BIN chunk")
            elif bin_chunk < b["byteLength"]: odd.append(f"BIN chunk {bin_chunk} < byteLength {b['byteLength']}")
        elif not uri.startswith("data:"):
            p = os.path.join(os.path.dirname(path), uri)
            if not os.path.exists(p): odd.append(f"buffer {uri} missing")
            elif os.path.getsize(p) < b["byteLength"]: odd.append(f"buffer {uri} shorter than byteLength")
    acc = doc.get("accessors", [])
    anims = doc.get("animations", [])
    channels = sum(len(a.get("channels", [])) for a in anims)
    inputs = {s["input"] for a in anims for s in a.get("samplers", [])}
    keys = max((acc[i]["count"] for i in inputs), default=0)
    tmax = max((acc[i].get("max", [float("nan")])[0] for i in inputs), default=float("nan"))
    ctypes = sorted({ {5126: "f32", 5120: "i8", 5121: "u8", 5122: "i16", 5123: "u16"}.get(acc[s["output"]]["componentType"], "?")
                     for a in anims for s in a.get("samplers", []) })
    paths = {}
    for a in anims:
        for c in a.get("channels", []):
            p = c["target"]["path"]; paths[p] = paths.get(p, 0) + 1
    if not anims: odd.append("no animation")
    if keys != frames: odd.append(f"{keys} keyframes for {frames} BVH frames")
    want = (frames - 1) * frame_time
    if anims and abs(tmax - want) > 1e-3 * max(1.0, want): odd.append(f"last time {tmax:.6g} s, expected {want:.6g} s")
    print(f"nodes={len(doc.get('nodes', []))} skins={len(doc.get('skins', []))} meshes={len(doc.get('meshes', []))} "
          f"animations={len(anims)} channels={channels} "
          f"({' '.join(f'{k}:{v}' for k, v in sorted(paths.items()))}) time_accessors={len(inputs)} "
          f"keyframes={keys} last_time={tmax:.6g} outputs={'/'.join(ctypes)} "
          f"generator=\"{doc.get('asset', {}).get('generator', '')}\"")
    print("odd: " + ("; ".join(odd) if odd else "none"))
except Exception as e:  # noqa: BLE001 - a report, not a test
    print(f"unreadable: {e!r}")
    print("odd: could not read the output")
PY
have_validator=no
if ((validate)) && command -v node >/dev/null && [[ -d $oracle/node_modules/gltf-validator ]]; then
  have_validator=yes
  cat >"$tmp/validate.cjs" <<'JS'
// validate.cjs ORACLE_DIR FILE: the Khronos glTF-Validator's counts, as one JSON line.
const path = require('path');
const fs = require('fs');
const { createRequire } = require('module');
const validator = createRequire(path.join(process.argv[2], 'package.json'))('gltf-validator');
const file = process.argv[3];
const dir = path.dirname(file);
validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
  uri: path.basename(file), maxIssues: 1000,
  externalResourceFunction: (uri) => new Promise((resolve, reject) =>
    fs.readFile(path.join(dir, decodeURIComponent(uri)), (e, d) => e ? reject(String(e)) : resolve(new Uint8Array(d)))),
}).then((r) => {
  const codes = {};
  for (const m of r.issues.messages) {
    const k = `${['error', 'warning', 'info', 'hint'][m.severity]} ${m.code}`;
    codes[k] = (codes[k] || 0) + 1;
  }
  console.log(`errors=${r.issues.numErrors} warnings=${r.issues.numWarnings} infos=${r.issues.numInfos} ` +
    `hints=${r.issues.numHints}` + (Object.keys(codes).length ? ` [${Object.entries(codes).map(([k, n]) => `${k} ×${n}`).join(', ')}]` : ''));
}, (e) => { console.log(`validator failed: ${e}`); process.exit(1); });
JS
elif ((validate)); then
  note "Khronos glTF-Validator not found in $oracle/node_modules (cd tests/oracle && npm ci); structure checks only"
fi

# --- runs -------------------------------------------------------------------------------------
rows=()      # "label|form|status|wall_s|rss_kb|out_bytes|check"
details=()   # per-row check lines
measure() {  # LABEL FORM OUTNAME CMD...   (the command writes into $tmp/out/OUTNAME)
  local label=$1 form=$2 outname=$3; shift 3
  local best='' rss=0 status=ok r t0 t1 rc out_bytes=0 line
  for ((r = 1; r <= reps; r++)); do
    rm -rf "$tmp/out" && mkdir "$tmp/out"
    t0=$(now)
    rc=0
    /usr/bin/time -v -o "$tmp/time.txt" timeout --kill-after=10 "$timeout_s" "$@" >"$tmp/run.txt" 2>&1 || rc=$?
    t1=$(now)
    if ((rc == 124 || rc == 137)) || grep -q 'Command terminated by signal 9' "$tmp/time.txt" 2>/dev/null; then
      status="TIMEOUT(${timeout_s}s)"; break
    elif ((rc != 0)) || [[ ! -s $tmp/out/$outname ]]; then
      status="FAILED(rc=$rc)"
      note "$label failed:"; sed 's/^/  /' "$tmp/run.txt" | tail -15 >&2
      break
    fi
    best=$(awk -v a="$t0" -v b="$t1" -v best="$best" 'BEGIN { d = b - a; if (best == "" || d < best) best = d; printf "%.4f", best }')
    line=$(time_rss_kb "$tmp/time.txt")
    ((line > rss)) && rss=$line
    note "$label run $r/$reps: $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }') s, $((line / 1024)) MiB"
  done
  local check="" ; local odd=""
  if [[ $status == ok ]]; then
    out_bytes=$(find "$tmp/out" -type f -printf '%s\n' | awk '{ s += $1 } END { print s + 0 }')
    if ((validate)); then
      local ins
      ins=$(python3 "$tmp/inspect.py" "$tmp/out/$outname" "$bvh_frames" "$bvh_frame_time")
      check=$(sed -n 1p <<<"$ins"); odd=$(sed -n 2p <<<"$ins")
      if [[ $have_validator == yes ]]; then
        check+=$'\n      validator: '$(node "$tmp/validate.cjs" "$oracle" "$tmp/out/$outname" 2>&1 | tail -1)
      fi
      check+=$'\n      '"$odd"
    fi
    if [[ -n ${POSEC_BENCH_KEEP:-} ]]; then
      mkdir -p "$POSEC_BENCH_KEEP/${label// /_}"
      cp -r "$tmp/out/." "$POSEC_BENCH_KEEP/${label// /_}/"
    fi
  fi
  rows+=("$label|$form|$status|${best:-0}|$rss|$out_bytes")
  details+=("$label: ${check:-(not checked)}")
  rm -rf "$tmp/out"
}

for form in $formats; do
  for j in $threads; do
    measure "posec -j $j .$form" "$form" "out.$form" "$posec" convert "$file" -o "$tmp/out/out.$form" -j "$j"
  done
  if [[ -z $assimp_note ]]; then
    fmt=glb2; [[ $form == gltf ]] && fmt=gltf2
    measure "assimp $fmt" "$form" "out.$form" assimp export "$file" "$tmp/out/out.$form" -f "$fmt"
  fi
done
if [[ -n ${POSEC_BENCH_KEEP:-} && -z ${POSEC_BENCH_BVH:-} ]]; then cp "$file" "$POSEC_BENCH_KEEP/"; fi

# --- table ------------------------------------------------------------------------------------
cpu=$(lscpu 2>/dev/null | sed -n 's/^Model name:[[:space:]]*//p' | head -1)
assimp_version=$(command -v assimp >/dev/null && assimp version 2>/dev/null | grep -m1 -i '^Version' || echo "-")
printf '\nBVH → glTF on %s (%.1f MB, %s frames)\n' "$file" "$(awk -v b="$bytes" 'BEGIN { print b / 1e6 }')" "$bvh_frames"
printf 'machine: %s cores, %s; posec: %s; assimp: %s\n' "$(nproc)" "${cpu:-?}" "$posec_version" "$assimp_version"
printf 'best wall time of %s runs each (timeout %s s); peak RSS: the largest of those runs; load average before: %s\n\n' \
  "$reps" "$timeout_s" "$load_before"
printf '%s\n' "${rows[@]}" | awk -F'|' -v in_bytes="$bytes" '
  { label[NR] = $1; form[NR] = $2; st[NR] = $3; wall[NR] = $4; rss[NR] = $5; out[NR] = $6
    if ($1 ~ /^assimp/ && $3 == "ok") { aw[$2] = $4; ar[$2] = $5; an[$2] = $1 } }
  END {
    printf "%-18s %-9s %9s %9s %10s %9s %8s %10s %10s\n", "tool", "status", "wall (s)", "MB/s in", "peak (MB)",
           "out (MB)", "peak/out", "speed-up", "mem ratio"
    for (i = 1; i <= NR; i++) {
      if (st[i] != "ok") { printf "%-18s %-9s\n", label[i], st[i]; continue }
      tr = "-"; mr = "-"
      if (label[i] ~ /^posec/ && (form[i] in aw)) {
        tr = sprintf("%.1fx", aw[form[i]] / wall[i])
        mr = sprintf("%.3fx", rss[i] / ar[form[i]])
      }
      printf "%-18s %-9s %9.3f %9.1f %10.1f %9.1f %7.2fx %10s %10s\n", label[i], st[i], wall[i], in_bytes / 1e6 / wall[i],
             rss[i] * 1024 / 1e6, out[i] / 1e6, rss[i] * 1024 / out[i], tr, mr
    }
    printf "\nspeed-up: assimp wall / posec wall, same output form; mem ratio: posec peak RSS / assimp peak RSS;\n"
    printf "peak/out: peak RSS / output size. MB = 10^6 bytes.\n"
    for (i = 1; i <= NR; i++) {
      if (st[i] != "ok" || label[i] !~ /^posec/ || !(form[i] in aw)) continue
      s = aw[form[i]] / wall[i]; m = rss[i] / ar[form[i]]; o = rss[i] * 1024 / out[i]
      printf "  %s vs %s: %.1fx faster (issue 7: >= 30x, %s), %.3fx the memory (< 1/3, %s), peak %.2fx output (issue 4: <= ~2x, %s)\n",
             label[i], an[form[i]], s, (s >= 30 ? "met" : "NOT met"), m, (m < 1 / 3 ? "met" : "NOT met"), o, (o <= 2 ? "met" : "NOT met")
    }
  }'
if ((validate)); then
  printf '\nchecks of the last output of each row:\n'
  printf '  %s\n' "${details[@]}"
fi
[[ -n $assimp_note ]] && printf '\nnote: %s\n' "$assimp_note"

# --- profile ------------------------------------------------------------------------------------
if ((profile_mb > 0)); then
  if ! command -v perf >/dev/null; then
    note "perf not found (Debian package linux-perf); no profile"
  else
    "$here/make_large_bvh.sh" "${POSEC_BENCH_SRC:-$bench_data/cmu_12_01_walk.bvh}" "$tmp/profile.bvh" "$profile_mb" >&2
    cat "$tmp/profile.bvh" >/dev/null
    # DWARF call graphs: the release build keeps no frame pointers. The report's trailing empty
    # columns are cut, and long symbols shortened, so the lines fit a terminal.
    tidy() { grep -E '^[[:space:]]+[0-9.]+%' | sed -E 's/[[:space:]-]+$//' | cut -c1-150; }
    if perf record -e cpu-clock -F 10000 --call-graph dwarf,16384 -o "$tmp/perf.data" -- \
        "$posec" convert "$tmp/profile.bvh" -o "$tmp/profile.glb" -j 1 >"$tmp/perf.txt" 2>&1; then
      printf '\nwhere posec convert → GLB spends its time (%s MiB input, -j 1, perf cpu-clock):\n' "$profile_mb"
      printf '  self %%, top 25:\n'
      perf report -i "$tmp/perf.data" --no-children --sort symbol --stdio -g none --percent-limit 0.3 2>/dev/null |
        tidy | head -25
      printf '  including callees (children %%, self %%), posec functions and the kernel'"'"'s page faults:\n'
      perf report -i "$tmp/perf.data" --children --sort symbol --stdio -g none --percent-limit 1 2>/dev/null |
        tidy | grep -E 'posec::|fast_float|exc_page_fault|memset|memcpy|__(sin|cos)' | grep -v '_Function_handler' | head -25
    else
      note "perf record failed:"; sed 's/^/  /' "$tmp/perf.txt" | tail -5 >&2
    fi
  fi
fi
