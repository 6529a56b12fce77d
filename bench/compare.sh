#!/usr/bin/env bash
# compare.sh: posec end to end beside the tools people use for the same jobs, on the same large real
# BVH, and a batch of 50 real clips at -j 1 and -j 2.
#
#   bench/compare.sh                            # everything, on a ≥ 100 MiB BVH
#   bench/compare.sh --size 5 --peer-timeout 60 # a quick run
#   bench/compare.sh --only posec,bvhio         # posec and one peer (see --help for the names)
#   bench/compare.sh --posec build/h-bench/posec
#
# The input is made by make_large_bvh.sh: cmu_12_01_walk.bvh's motion (a real CMU capture, 31 joints
# and 62 channels) repeated until the file is ≥ SIZE MiB (or --input FILE). The page cache is warmed
# first. Each run is `/usr/bin/time -v timeout T CMD`: wall time from `date` around it, peak memory
# its "Maximum resident set size". posec runs --reps times (best wall time, largest peak kept), the
# peers once each. Every output is checked before a time counts (a GLB's header, a .gltf's .bin, a
# CSV's line count against the BVH's frames), so a peer that breaks down is not reported as fast.
#
# Jobs and tools (each tool's own CLI, or the smallest driver in bench/peers/ for the same job):
#   glb        BVH → GLB                 posec convert BIG -o out.glb -j J
#                                        assimp export BIG out.glb -f glb2
#   gltf       BVH → .gltf + .bin        posec convert BIG -o out.gltf -j J
#                                        assimp export BIG out.gltf -f gltf2
#   positions  BVH → world positions CSV posec convert BIG -o out.csv --csv positions -j J
#                                        bvh-converter BIG                (PyPI bvh-converter)
#                                        bvh2csv -p -e -o DIR BIG         (PyPI bvhtoolbox)
#                                        python bench/peers/bvhio_positions.py BIG out.csv (PyPI bvhio)
#                                        node tests/oracle/three_bvh_positions.mjs BIG > out.csv
#                                          (three.js BVHLoader + Object3D world matrices)
#   matrices   BVH → world matrices CSV  posec convert BIG -o out.csv -j J   (no peer writes these)
#   read       read + check, no output   posec validate BIG
#   batch      50 real clips → GLB       posec convert in/*.bvh --out-dir out --to glb -j 1, and -j N
# J is 1 and the number of cores. Ratios are peer / posec on the same job: wall time against posec
# -j 1 and against posec -j N, peak memory against posec -j 1. A peer stopped at the time limit is
# shown as "> T" s and its ratio as a lower bound.
#
# Installs what it needs unless --no-install: the Python peers into a venv (pip install -r
# bench/peers/requirements.txt, pinned versions), three.js with `npm ci` in tests/oracle, assimp with
# apt-get (as root). What cannot be installed is listed at the end with the command that would, and
# its rows say "missing".
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bench_name=compare.sh
# shellcheck source=bench/common.sh
source "$here/common.sh"
root=$bench_root

usage() {
  cat <<EOF
usage: bench/compare.sh [OPTIONS]

  --size MB            size of the made input in MiB (default 100)
  --input FILE         measure an existing BVH instead (also: POSEC_BENCH_BVH)
  --posec BIN          the posec to measure (also: POSEC); default BUILD_DIR/posec, built first
  --build-dir DIR      where posec is built when --posec is not given (also: POSEC_BUILD_DIR;
                       default build/release; configured with the release preset if needed)
  --reps N             posec runs per row, best wall time kept (default 3; the batch rows, a
                       fraction of a second each, run 3 × N times)
  --timeout S          time limit of one posec run (default 600)
  --peer-timeout S     time limit of one peer run (default 600)
  --only NAMES         comma-separated: posec, assimp, bvh-converter, bvhtoolbox, bvhio, three, batch
                       (posec's rows for the jobs of the peers named are always run, except with
                       --only batch alone)
  --batch-clips N      clips in the batch (default 50)
  --venv DIR           venv of the Python peers (also: POSEC_BENCH_VENV; default build/bench-venv)
  --no-install         install nothing; report what is missing
  --keep DIR           keep the input and the outputs of the last run of each row in DIR
  -h, --help           this text

Environment: POSEC_TEST_DATA (folder of real BVH files, default ../shared/data/bvh), POSEC_BENCH_SRC
(the clip to repeat, default cmu_12_01_walk.bvh there), PYTHON (default python3), NODE (default node),
POSEC_BENCH_NODE_HEAP_MB (node's --max-old-space-size, default 16384: room for three.js on a large file).
EOF
}

# --- options ----------------------------------------------------------------------------------
size_mb=100
input=${POSEC_BENCH_BVH:-}
posec=${POSEC:-}
build=${POSEC_BUILD_DIR:-$root/build/release}
reps=3
timeout_s=600
peer_timeout=600
only=
batch_clips=50
venv=${POSEC_BENCH_VENV:-$root/build/bench-venv}
install=1
keep=
python=${PYTHON:-python3}
node=${NODE:-node}
node_heap=${POSEC_BENCH_NODE_HEAP_MB:-16384}
while (($#)); do
  case $1 in
    --size) size_mb=${2:?}; shift 2 ;;
    --input) input=${2:?}; shift 2 ;;
    --posec) posec=${2:?}; shift 2 ;;
    --build-dir) build=${2:?}; shift 2 ;;
    --reps) reps=${2:?}; shift 2 ;;
    --timeout) timeout_s=${2:?}; shift 2 ;;
    --peer-timeout) peer_timeout=${2:?}; shift 2 ;;
    --only) only=${2:?}; shift 2 ;;
    --batch-clips) batch_clips=${2:?}; shift 2 ;;
    --venv) venv=${2:?}; shift 2 ;;
    --no-install) install=0; shift ;;
    --keep) keep=${2:?}; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) usage >&2; die "unknown option '$1'" ;;
  esac
done
for v in size_mb reps timeout_s peer_timeout batch_clips node_heap; do
  [[ ${!v} =~ ^[1-9][0-9]*$ ]] || die "$v must be a positive whole number, got '${!v}'"
done
all_names="posec assimp bvh-converter bvhtoolbox bvhio three batch"
selected=" ${only//,/ } "
[[ -n $only ]] || selected=" $all_names "
for n in $selected; do [[ " $all_names " == *" $n "* ]] || die "--only: unknown name '$n' (one of: $all_names)"; done
wants() { [[ $selected == *" $1 "* ]]; }
big_file_runs=yes
[[ ${selected// /} == batch ]] && big_file_runs=no

# --- what must be there -----------------------------------------------------------------------
missing=()
[[ -x /usr/bin/time ]] || missing+=("/usr/bin/time (Debian package: time)")
command -v timeout >/dev/null || missing+=("timeout (Debian package: coreutils)")
if [[ -z $posec ]]; then
  command -v cmake >/dev/null || missing+=("cmake (Debian package: cmake)")
  command -v ninja >/dev/null || missing+=("ninja (Debian package: ninja-build)")
fi
require_tools ""

tmp=$(mktemp -d "${TMPDIR:-/tmp}/posec_compare.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
absent=()   # "name|why and how to install"

if [[ -z $posec ]]; then
  note "building posec in $build …"
  build_posec "$build" posec_cli >"$tmp/build.txt" 2>&1 ||
    { tail -20 "$tmp/build.txt" | sed 's/^/  /' >&2; die "build failed: cmake --build $build --target posec_cli"; }
  posec=$build/posec
fi
[[ -x $posec ]] || die "no posec at $posec (--posec BIN, or build it: cmake --preset release && cmake --build build/release --target posec_cli)"
posec=$(cd "$(dirname "$posec")" && pwd)/$(basename "$posec")
posec_version=$("$posec" --version 2>/dev/null | head -1 || echo "?")
cores=$(nproc)

# assimp
if wants assimp && [[ $big_file_runs == yes ]]; then
  if ((install)); then ensure_assimp; else
    assimp_note=; command -v assimp >/dev/null || assimp_note="not installed (sudo apt-get install assimp-utils)"
  fi
  [[ -z $assimp_note ]] || absent+=("assimp|$assimp_note")
fi

# Python peers: a venv with the pinned requirements; a stamp keeps it from being reinstalled.
reqs=$here/peers/requirements.txt
py_ok=no
if [[ $big_file_runs == yes ]] && { wants bvh-converter || wants bvhtoolbox || wants bvhio; }; then
  stamp=$venv/.posec-requirements
  if [[ -x $venv/bin/python ]] && cmp -s "$reqs" "$stamp"; then
    py_ok=yes
  elif ((install)); then
    note "installing the Python peers into $venv (pip install -r bench/peers/requirements.txt) …"
    if { [[ -x $venv/bin/python ]] || "$python" -m venv "$venv" >"$tmp/venv.txt" 2>&1; } &&
       "$venv/bin/python" -m pip install -q --disable-pip-version-check -r "$reqs" >"$tmp/pip.txt" 2>&1; then
      cp "$reqs" "$stamp"; py_ok=yes
    else
      cat "$tmp/venv.txt" "$tmp/pip.txt" 2>/dev/null | tail -5 | sed 's/^/  /' >&2
    fi
  fi
  if [[ $py_ok == no ]]; then
    why="no venv with bench/peers/requirements.txt at $venv (python3 -m venv $venv && $venv/bin/pip install -r bench/peers/requirements.txt; Debian: python3-venv)"
    for n in bvh-converter bvhtoolbox bvhio; do wants $n && absent+=("$n|$why"); done
  fi
fi

# three.js from the test oracle
oracle=$root/tests/oracle
three_ok=no
if wants three && [[ $big_file_runs == yes ]]; then
  if ! command -v "$node" >/dev/null; then
    absent+=("three|node not installed (Debian packages: nodejs npm; then cd tests/oracle && npm ci)")
  else
    if [[ ! -f $oracle/node_modules/three/examples/jsm/loaders/BVHLoader.js ]] && ((install)); then
      note "three.js missing: npm ci in tests/oracle …"
      (cd "$oracle" && npm ci --no-audit --no-fund >"$tmp/npm.txt" 2>&1) || tail -5 "$tmp/npm.txt" | sed 's/^/  /' >&2
    fi
    if [[ -f $oracle/node_modules/three/examples/jsm/loaders/BVHLoader.js ]]; then three_ok=yes; else
      absent+=("three|three.js not in tests/oracle/node_modules (cd tests/oracle && npm ci)")
    fi
  fi
fi

# --- measuring ----------------------------------------------------------------------------------
rows=()   # "tool|job|threads|status|wall_s|rss_kb|out_bytes|cpu_percent"
frames=0
check_output() {  # JOB DIR → 0 when DIR holds a plausible output of JOB; else prints why
  local job=$1 dir=$2 f lines
  case $job in
    glb)
      f=$(find "$dir" -name '*.glb' -size +0 | head -1)
      [[ -n $f ]] || { echo "no .glb written"; return 1; }
      [[ $(head -c 4 "$f") == glTF ]] || { echo "$f is not a GLB (no glTF magic)"; return 1; } ;;
    gltf)
      f=$(find "$dir" -name '*.gltf' -size +0 | head -1)
      [[ -n $f ]] || { echo "no .gltf written"; return 1; }
      [[ -n $(find "$dir" -name '*.bin' -size +0 | head -1) ]] || { echo "no .bin beside the .gltf"; return 1; } ;;
    positions | matrices)
      f=$(find "$dir" -name '*.csv' -size +0 | head -1)
      [[ -n $f ]] || { echo "no CSV written"; return 1; }
      lines=$(wc -l <"$f")
      ((lines > frames)) || { echo "$f has $lines lines for $frames frames"; return 1; } ;;
    batch)
      lines=$(find "$dir" -name '*.glb' -size +0 | wc -l)
      ((lines == batch_clips)) || { echo "$lines of $batch_clips GLB files written"; return 1; } ;;
    read) ;;
  esac
}
# measure TOOL JOB THREADS REPS TIMEOUT STDOUT CMD…: runs CMD in a fresh $tmp/out (cwd), stdout to
# $tmp/out/STDOUT (or a log when STDOUT is -), and appends a row.
measure() {
  local tool=$1 job=$2 threads=$3 n=$4 limit=$5 stdout=$6; shift 6
  local r rc t0 t1 wall best='' rss=0 kb status=ok out_bytes=0 why sink cpu=0 pc
  for ((r = 1; r <= n; r++)); do
    rm -rf "$tmp/out" && mkdir "$tmp/out"
    sink=$tmp/run.txt; [[ $stdout == - ]] || sink=$tmp/out/$stdout
    rc=0
    t0=$(now)
    (cd "$tmp/out" && /usr/bin/time -v -o "$tmp/time.txt" timeout --kill-after=10 "$limit" "$@" >"$sink" 2>"$tmp/err.txt") || rc=$?
    t1=$(now)
    wall=$(elapsed "$t0" "$t1")
    kb=$(time_rss_kb "$tmp/time.txt" 2>/dev/null || echo 0)
    ((${kb:-0} > rss)) && rss=$kb
    if ((rc == 124 || rc == 137)); then
      status=timeout; best=$limit
      note "$tool $job: stopped at the $limit s limit (peak so far $((rss / 1024)) MiB)"
      break
    elif ((rc != 0)); then
      status="failed"; note "$tool $job -j $threads failed (exit $rc):"; tail -8 "$tmp/err.txt" "$tmp/run.txt" 2>/dev/null | sed 's/^/  /' >&2
      break
    elif ! why=$(check_output "$job" "$tmp/out"); then
      status="bad-output"; note "$tool $job: exit 0 but $why"; tail -5 "$tmp/err.txt" | sed 's/^/  /' >&2
      break
    fi
    pc=$(sed -n 's/^[[:space:]]*Percent of CPU this job got: *\([0-9]*\)%.*/\1/p' "$tmp/time.txt")
    if awk -v w="$wall" -v b="$best" 'BEGIN { exit !(b == "" || w < b) }'; then best=$wall; cpu=${pc:-0}; fi
    note "$tool $job${threads:+ -j $threads}: run $r/$n $wall s, $((kb / 1024)) MiB"
  done
  if [[ $status == ok ]]; then
    out_bytes=$(find "$tmp/out" -type f ! -name '*.bvh' -printf '%s\n' | awk '{ s += $1 } END { print s + 0 }')
    if [[ -n $keep ]]; then
      mkdir -p "$keep/$tool-$job${threads:+-j$threads}"
      find "$tmp/out" -mindepth 1 -maxdepth 1 ! -name '*.bvh' -exec cp -r {} "$keep/$tool-$job${threads:+-j$threads}/" \;
    fi
  fi
  rows+=("$tool|$job|${threads:--}|$status|${best:-0}|$rss|$out_bytes|$cpu")
  rm -rf "$tmp/out"
}

# --- the large input --------------------------------------------------------------------------
if [[ $big_file_runs == yes ]]; then
  if [[ -n $input ]]; then
    [[ -r $input ]] || die "cannot read $input"
    file=$(cd "$(dirname "$input")" && pwd)/$(basename "$input")
  else
    file=$tmp/big.bvh
    POSEC_BENCH_BVH='' make_input "$file" "$size_mb" >/dev/null
  fi
  bytes=$(stat -L -c %s "$file")
  frames=$(grep -m1 -a -E '^[[:space:]]*Frames:' "$file" | tr -dc '0-9')
  [[ -n $keep && -z $input ]] && { mkdir -p "$keep"; cp "$file" "$keep/"; }
  warm "$file"
  load_before=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo "?")
  note "input: $file, $bytes bytes, $frames frames; load average $load_before"

  # posec: the reference rows of every job a selected tool does.
  jobs=" glb gltf positions matrices read "
  if [[ -n $only ]] && ! wants posec; then
    jobs=" "
    wants assimp && jobs+="glb gltf "
    { wants bvh-converter || wants bvhtoolbox || wants bvhio || wants three; } && jobs+="positions "
  fi
  threads_list=1; ((cores > 1)) && threads_list="1 $cores"
  for job in $jobs; do
    for j in $threads_list; do
      case $job in
        glb) measure posec glb "$j" "$reps" "$timeout_s" - "$posec" convert "$file" -o out.glb -j "$j" ;;
        gltf) measure posec gltf "$j" "$reps" "$timeout_s" - "$posec" convert "$file" -o out.gltf -j "$j" ;;
        positions) measure posec positions "$j" "$reps" "$timeout_s" - "$posec" convert "$file" -o out.csv --csv positions -j "$j" ;;
        matrices) measure posec matrices "$j" "$reps" "$timeout_s" - "$posec" convert "$file" -o out.csv -j "$j" ;;
        read) [[ $j == 1 ]] && measure posec read "" "$reps" "$timeout_s" - "$posec" validate "$file" ;;
      esac
    done
  done

  # peers, once each
  if wants assimp && [[ -z ${assimp_note:-} ]]; then
    measure assimp glb "" 1 "$peer_timeout" - assimp export "$file" out.glb -f glb2
    measure assimp gltf "" 1 "$peer_timeout" - assimp export "$file" out.gltf -f gltf2
  fi
  if [[ $py_ok == yes ]]; then
    # bvh-converter writes IN_worldpos.csv beside its input: it gets a link to the file in its folder.
    # shellcheck disable=SC2016  # $1, $2 are the inner shell's
    wants bvh-converter && measure bvh-converter positions "" 1 "$peer_timeout" - \
      bash -c 'ln -s "$1" big.bvh && exec "$2" big.bvh' _ "$file" "$venv/bin/bvh-converter"
    wants bvhtoolbox && measure bvhtoolbox positions "" 1 "$peer_timeout" - \
      "$venv/bin/bvh2csv" -p -e -o . "$file"
    wants bvhio && measure bvhio positions "" 1 "$peer_timeout" - \
      "$venv/bin/python" "$here/peers/bvhio_positions.py" "$file" out.csv
  fi
  if [[ $three_ok == yes ]]; then
    measure three positions "" 1 "$peer_timeout" out.csv \
      "$node" --max-old-space-size="$node_heap" "$oracle/three_bvh_positions.mjs" "$file"
  fi
fi

# --- batch: 50 real clips, -j 1 against -j N ------------------------------------------------------
batch_line=
if wants batch; then
  mkdir -p "$tmp/batch/in" "$tmp/probe"
  good=() failed=()
  for f in "$bench_data"/*.bvh; do
    [[ -r $f ]] || continue
    if "$posec" -q convert "$f" -o "$tmp/probe/x.glb" >/dev/null 2>&1; then good+=("$f"); else failed+=("$(basename "$f")"); fi
  done
  rm -rf "$tmp/probe"
  if ((${#good[@]} == 0)); then
    absent+=("batch|no BVH file in $bench_data that posec converts (set POSEC_TEST_DATA)")
  else
    for ((i = 0; i < batch_clips; i++)); do
      f=${good[i % ${#good[@]}]}
      cp "$f" "$tmp/batch/in/$(printf '%02d' "$i")_$(basename "$f")"
    done
    batch_bytes=$(du -cb "$tmp/batch/in" | tail -1 | cut -f1)
    warm_all() { cat "$tmp"/batch/in/*.bvh >/dev/null; }
    warm_all
    note "batch: $batch_clips clips (copies of ${#good[@]} real files from $bench_data; posec fails on ${failed[*]:-none}), $batch_bytes bytes"
    batch_threads=1; ((cores > 1)) && batch_threads="1 $cores"
    # A batch run takes a fraction of a second, in which the shared machine's noise is ±10 %: more
    # runs keep the best of each row, and so their ratio, steady.
    for j in $batch_threads; do
      # shellcheck disable=SC2016  # $1.. are the inner shell's
      measure posec batch "$j" "$((3 * reps))" "$timeout_s" - \
        bash -c 'exec "$1" convert "$2"/*.bvh --out-dir . --to glb -j "$3"' _ "$posec" "$tmp/batch/in" "$j"
    done
    batch_line="$batch_clips clips (copies of ${#good[@]} real files from $(cd "$bench_data" && pwd)), $(awk -v b="$batch_bytes" 'BEGIN { printf "%.1f MB", b / 1e6 }') → GLB"
  fi
fi

# --- report -----------------------------------------------------------------------------------
printf '\n'
if [[ $big_file_runs == yes ]]; then
  printf 'input: %s (%.1f MB, %s frames: %s repeated)\n' "$(basename "$file")" \
    "$(awk -v b="$bytes" 'BEGIN { print b / 1e6 }')" "$frames" "$(basename "${POSEC_BENCH_SRC:-cmu_12_01_walk.bvh}")"
fi
printf 'machine: %s; load average before: %s\n' "$(machine_line)" "${load_before:-$(cut -d' ' -f1-3 /proc/loadavg)}"
printf 'posec: %s (%s); posec best of %s runs, peers 1 run; limits %s s (posec), %s s (peers); %s\n' \
  "$posec_version" "$posec" "$reps" "$timeout_s" "$peer_timeout" "$(date -u +%Y-%m-%d)"
[[ -n $batch_line ]] && printf 'batch: %s, best of %s runs\n' "$batch_line" "$((3 * reps))"
printf '\n'
printf '%s\n' "${rows[@]}" | awk -F'|' -v bytes="${bytes:-0}" -v cores="$cores" '
  function mb(kb) { return kb * 1024 / 1e6 }
  { tool[NR] = $1; job[NR] = $2; th[NR] = $3; st[NR] = $4; wall[NR] = $5; rss[NR] = $6; out[NR] = $7; cpu[NR] = $8
    if ($1 == "posec" && $4 == "ok") { if ($3 == "1" || $3 == "-") { w1[$2] = $5; r1[$2] = $6 } else { wn[$2] = $5 } } }
  END {
    printf "| %-13s | %-9s | %2s | %8s | %5s | %8s | %7s | %11s | %11s | %12s |\n", "tool", "job", "-j", "wall s", "CPU", "peak MB",
           "out MB", "t / posec1", "t / posec" cores, "mem / posec1"
    printf "|%s|%s|%s|%s|%s|%s|%s|%s|%s|%s|\n", "---------------", "-----------", "----", "---------:", "------:", "---------:",
           "--------:", "------------:", "------------:", "-------------:"
    for (i = 1; i <= NR; i++) {
      t = wall[i]; r = rss[i]; lb = ""
      if (st[i] == "timeout") { ws = sprintf("> %d", t); lb = "> "; ps = sprintf(">= %.0f", mb(r)) }
      else if (st[i] != "ok") { ws = st[i]; ps = "-" }
      else { ws = sprintf("%.3f", t); ps = sprintf("%.0f", mb(r)) }
      os = (st[i] == "ok" && job[i] != "read") ? sprintf("%.1f", out[i] / 1e6) : "-"
      a = "-"; b = "-"; m = "-"
      ok = (st[i] == "ok" || st[i] == "timeout")
      if (tool[i] != "posec" && ok) {
        if (job[i] in w1) a = sprintf("%s%.1fx", lb, t / w1[job[i]])
        if (job[i] in wn) b = sprintf("%s%.1fx", lb, t / wn[job[i]])
        if (job[i] in r1) m = sprintf("%s%.1fx", (st[i] == "timeout" ? ">= " : ""), r / r1[job[i]])
      } else if (tool[i] == "posec" && th[i] != "1" && th[i] != "-" && st[i] == "ok" && (job[i] in w1)) {
        a = sprintf("%.2fx", t / w1[job[i]])
      }
      cs = (st[i] == "ok") ? sprintf("%d%%", cpu[i]) : "-"
      printf "| %-13s | %-9s | %2s | %8s | %5s | %8s | %7s | %11s | %11s | %12s |\n", tool[i], job[i], th[i], ws, cs, ps, os, a, b, m
    }
  }'
printf '\nt / posec1, t / posec%s: wall time of the row / posec'"'"'s on the same job at -j 1, at -j %s (for posec -j %s\n' "$cores" "$cores" "$cores"
printf 'rows: its time / its own -j 1 time); mem / posec1: peak RSS / posec -j 1'"'"'s. CPU: (user + sys) / wall of that\n'
printf 'run, as /usr/bin/time gives it (200%% = two cores busy). MB = 10^6 bytes. "> T": stopped at the time limit, so\n'
printf 'the ratios are lower bounds; its peak is the peak until then.\n'

# issue 7's targets, from the rows above
printf '%s\n' "${rows[@]}" | awk -F'|' -v bytes="${bytes:-0}" '
  $4 == "ok" { k = $1 "|" $2 "|" $3; w[k] = $5; r[k] = $6; o[k] = $7; order[++n] = k }
  function yes(c) { return c ? "met" : "NOT met" }
  END {
    printf "\nissue 7 targets:\n"
    if (("posec|glb|1" in w) && ("assimp|glb|-" in w)) {
      s = w["assimp|glb|-"] / w["posec|glb|1"]; m = r["posec|glb|1"] / r["assimp|glb|-"]
      printf "  BVH → GLB vs assimp glb2 (-j 1): %.1fx faster (>= 30x: %s), %.3fx its memory (< 1/3: %s)\n", s, yes(s >= 30), m, yes(m < 1 / 3)
    }
    for (i = 1; i <= n; i++) {
      k = order[i]; split(k, p, "|")
      if (p[1] == "posec" && (p[2] == "positions" || p[2] == "matrices")) {
        t = o[k] / 1e6 / w[k]
        printf "  BVH → %s CSV -j %s: %.0f MB/s of CSV written (>= 200: %s), peak %.0f MB for a %.0f MB output\n", p[2], p[3], t,
               yes(t >= 200), r[k] * 1024 / 1e6, o[k] / 1e6
      }
      if (p[1] == "posec" && p[2] == "read") printf "  read + check (posec validate): %.0f MB/s of BVH, peak %.0f MB\n", bytes / 1e6 / w[k], r[k] * 1024 / 1e6
    }
    bn = ""
    for (k in w) { split(k, p, "|"); if (p[1] == "posec" && p[2] == "batch" && p[3] != "1") bn = k }
    if (("posec|batch|1" in w) && bn != "") {
      split(bn, p, "|"); q = w[bn] / w["posec|batch|1"]
      printf "  batch -j %s / -j 1: %.2fx the time (<= 0.6: %s)\n", p[3], q, yes(q <= 0.6)
    }
  }'

if ((${#absent[@]})); then
  printf '\nnot measured:\n'
  printf '%s\n' "${absent[@]}" | awk -F'|' '{ printf "  %-14s %s\n", $1, $2 }'
fi
