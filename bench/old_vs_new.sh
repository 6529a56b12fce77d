#!/usr/bin/env bash
# old_vs_new.sh: two posec binaries, OLD and NEW, end to end in the same run on the same inputs, for
# every input → output pair the pipeline supports: wall time new/old, the peak RSS of each, and
# whether peak RSS stays flat as the clip grows (RSS on the largest input / on the smallest).
#
#   bench/old_vs_new.sh --old /work/old-3914ecd/posec --new build/release/posec
#   bench/old_vs_new.sh --old A --new B --sizes 2,6 --reps 1 --jobs 1     # a quick run
#
# Inputs, made once for each size S (MiB) in the work folder: big.bvh, a BVH of ≥ S MiB
# (make_large_bvh.sh: cmu_12_01_walk.bvh's motion repeated), then from it, with NEW,
# s.json + p.pose.csv (posec convert big.bvh -o s.json --poses p.pose.csv) and p.pose.json.
#
# Pairs (-j J for each J of --jobs; validate has no -j):
#   bvh-matrices   posec convert big.bvh -o out.csv -j J                   BVH → world matrices CSV
#   bvh-positions  posec convert big.bvh -o out.csv --csv positions -j J   BVH → world positions CSV
#   bvh-glb        posec convert big.bvh -o out.glb -j J                   BVH → GLB
#   bvh-gltf       posec convert big.bvh -o out.gltf -j J                  BVH → .gltf + .bin
#   bvh-bvh        posec convert big.bvh -o out.bvh -j J                   BVH → BVH
#   bvh-json       posec convert big.bvh -o out.json --poses out.pose.csv -j J   → skeleton + pose CSV
#   csv-glb        posec compile s.json p.pose.csv -o out.glb -j J         pose CSV → GLB
#   json-glb       posec compile s.json p.pose.json -o out.glb -j J        pose JSON → GLB
#   csv-matrices   posec compile s.json p.pose.csv -o out.csv -j J         pose CSV → world CSV
#   validate       posec validate big.bvh                                  read + check only
#
# Each run is `/usr/bin/time -v timeout T CMD` in a fresh output folder (its cwd): wall time from
# `date` around it, peak memory its "Maximum resident set size". OLD and NEW alternate run by run
# (OLD, NEW, OLD, NEW, …) so the machine's noise falls on both alike; each keeps its best wall time
# and its largest peak over --reps runs. The inputs of a pair are read twice before its runs (page
# cache). After each run the output folder (every file, and the command's stdout) is reduced to one
# md5 digest and removed, so no output is left on the disk, or in writeback, during the next run; two
# equal digests stand for `cmp` saying the outputs are byte-identical. A row's note says "bytes
# differ" when OLD's and NEW's outputs are not identical, "old varies"/"new varies" when one binary's
# output changed from run to run, "new -j2 != -j1" when it changed with the thread count, and
# "old failed"/"new failed" (exit status, the last lines of its stderr on this script's stderr).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bench_name=old_vs_new.sh
# shellcheck source=bench/common.sh
source "$here/common.sh"

usage() {
  cat <<EOF
usage: bench/old_vs_new.sh --old BIN --new BIN [OPTIONS]

  --old BIN          the posec to compare against
  --new BIN          the posec under test (also makes the pose CSV / JSON inputs)
  --sizes LIST       comma-separated input sizes in MiB (default 10,100)
  --reps N           runs of each binary per row, alternating; best wall time kept (default 5)
  --jobs LIST        thread counts, space- or comma-separated (default "1 2")
  --workdir DIR      where the inputs and outputs go: a new folder made inside DIR
                     (default: a temp folder in \${TMPDIR:-/tmp})
  --keep             keep that folder (inputs) at the end; removed otherwise
  --timeout S        time limit of one run (default 1800)
  -h, --help         this text

Environment: POSEC_TEST_DATA (folder of real BVH files, default ../shared/data/bvh beside the
repository), POSEC_BENCH_SRC (the clip to repeat, default cmu_12_01_walk.bvh there).
EOF
}

# --- options ----------------------------------------------------------------------------------
old=
new=
sizes_opt=10,100
reps=5
jobs_opt="1 2"
workdir=
keep=0
timeout_s=1800
while (($#)); do
  case $1 in
    --old) old=${2:?--old needs a value}; shift 2 ;;
    --new) new=${2:?--new needs a value}; shift 2 ;;
    --sizes) sizes_opt=${2:?--sizes needs a value}; shift 2 ;;
    --reps) reps=${2:?--reps needs a value}; shift 2 ;;
    --jobs) jobs_opt=${2:?--jobs needs a value}; shift 2 ;;
    --workdir) workdir=${2:?--workdir needs a value}; shift 2 ;;
    --keep) keep=1; shift ;;
    --timeout) timeout_s=${2:?--timeout needs a value}; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) usage >&2; die "unknown option '$1'" ;;
  esac
done
[[ -n $old && -n $new ]] || { usage >&2; die "--old and --new are both needed"; }
for v in reps timeout_s; do
  [[ ${!v} =~ ^[1-9][0-9]*$ ]] || die "$v must be a positive whole number, got '${!v}'"
done
read -r -a sizes <<<"${sizes_opt//,/ }"
((${#sizes[@]})) || die "--sizes: no size given"
for s in "${sizes[@]}"; do [[ $s =~ ^[1-9][0-9]*$ ]] || die "--sizes: '$s' is not a positive whole number of MiB"; done
mapfile -t sizes < <(printf '%s\n' "${sizes[@]}" | sort -n -u)
read -r -a jobs <<<"${jobs_opt//,/ }"
((${#jobs[@]})) || die "--jobs: no thread count given"
for j in "${jobs[@]}"; do [[ $j =~ ^[0-9]+$ ]] || die "--jobs: '$j' is not a whole number"; done

abs_bin() {  # BIN: an absolute path to an executable, or die
  local b=$1
  [[ $b == */* ]] || b=$(command -v "$b" 2>/dev/null || echo "$b")
  [[ -f $b && -x $b ]] || die "not an executable: $1"
  echo "$(cd "$(dirname "$b")" && pwd)/$(basename "$b")"
}
old=$(abs_bin "$old")
new=$(abs_bin "$new")

missing=()
[[ -x /usr/bin/time ]] || missing+=("/usr/bin/time (Debian package: time)")
command -v timeout >/dev/null || missing+=("timeout (Debian package: coreutils)")
command -v md5sum >/dev/null || missing+=("md5sum (Debian package: coreutils)")
require_tools ""

if [[ -n $workdir ]]; then
  mkdir -p "$workdir" || die "cannot make $workdir"
  wd=$(mktemp -d "$workdir/old_vs_new.XXXXXX")
else
  wd=$(mktemp -d "${TMPDIR:-/tmp}/old_vs_new.XXXXXX")
fi
wd=$(cd "$wd" && pwd)
cleanup() {
  if ((keep)); then rm -rf "$wd/out"; note "kept $wd"; else rm -rf "$wd"; fi
}
trap cleanup EXIT
out=$wd/out

old_version=$("$old" --version 2>/dev/null | head -1 || true)
new_version=$("$new" --version 2>/dev/null | head -1 || true)

# --- inputs -----------------------------------------------------------------------------------
declare -A in_bvh_bytes in_frames in_json_bytes in_csv_bytes in_pjson_bytes
for s in "${sizes[@]}"; do
  d=$wd/in/$s
  mkdir -p "$d"
  note "input $s MiB: making big.bvh …"
  POSEC_BENCH_BVH='' make_input "$d/big.bvh" "$s" >/dev/null
  note "input $s MiB: s.json + p.pose.csv, p.pose.json with NEW …"
  "$new" -q convert "$d/big.bvh" -o "$d/s.json" --poses "$d/p.pose.csv" >"$wd/gen.txt" 2>&1 ||
    { tail -5 "$wd/gen.txt" >&2; die "NEW could not make s.json + p.pose.csv from $d/big.bvh"; }
  "$new" -q convert "$d/big.bvh" -o "$d/s2.json" --poses "$d/p.pose.json" >"$wd/gen.txt" 2>&1 ||
    { tail -5 "$wd/gen.txt" >&2; die "NEW could not make p.pose.json from $d/big.bvh"; }
  cmp -s "$d/s.json" "$d/s2.json" || note "input $s MiB: the skeleton written beside p.pose.json differs from s.json (s.json is used)"
  rm -f "$d/s2.json" "$d"/*.d
  in_bvh_bytes[$s]=$(stat -c %s "$d/big.bvh")
  in_frames[$s]=$(grep -m1 -a -E '^[[:space:]]*Frames:' "$d/big.bvh" | tr -dc '0-9')
  in_json_bytes[$s]=$(stat -c %s "$d/s.json")
  in_csv_bytes[$s]=$(stat -c %s "$d/p.pose.csv")
  in_pjson_bytes[$s]=$(stat -c %s "$d/p.pose.json")
done

# --- pairs ------------------------------------------------------------------------------------
pairs=(bvh-matrices bvh-positions bvh-glb bvh-gltf bvh-bvh bvh-json csv-glb json-glb csv-matrices validate)
# pair_cmd PAIR BIN J DIR: sets cmd (the command line) and ins (the files it reads).
pair_cmd() {
  local p=$1 b=$2 j=$3 d=$4
  case $p in
    bvh-matrices) cmd=("$b" convert "$d/big.bvh" -o out.csv -j "$j"); ins=("$d/big.bvh") ;;
    bvh-positions) cmd=("$b" convert "$d/big.bvh" -o out.csv --csv positions -j "$j"); ins=("$d/big.bvh") ;;
    bvh-glb) cmd=("$b" convert "$d/big.bvh" -o out.glb -j "$j"); ins=("$d/big.bvh") ;;
    bvh-gltf) cmd=("$b" convert "$d/big.bvh" -o out.gltf -j "$j"); ins=("$d/big.bvh") ;;
    bvh-bvh) cmd=("$b" convert "$d/big.bvh" -o out.bvh -j "$j"); ins=("$d/big.bvh") ;;
    bvh-json) cmd=("$b" convert "$d/big.bvh" -o out.json --poses out.pose.csv -j "$j"); ins=("$d/big.bvh") ;;
    csv-glb) cmd=("$b" compile "$d/s.json" "$d/p.pose.csv" -o out.glb -j "$j"); ins=("$d/s.json" "$d/p.pose.csv") ;;
    json-glb) cmd=("$b" compile "$d/s.json" "$d/p.pose.json" -o out.glb -j "$j"); ins=("$d/s.json" "$d/p.pose.json") ;;
    csv-matrices) cmd=("$b" compile "$d/s.json" "$d/p.pose.csv" -o out.csv -j "$j"); ins=("$d/s.json" "$d/p.pose.csv") ;;
    validate) cmd=("$b" validate "$d/big.bvh"); ins=("$d/big.bvh") ;;
    *) die "internal: unknown pair $p" ;;
  esac
}
pair_jobs() { if [[ $1 == validate ]]; then echo -; else echo "${jobs[@]}"; fi; }

# run_one: runs cmd[] in a fresh $out, stdout into $out/stdout; sets r_rc, r_wall, r_kb, r_md5,
# then removes $out.
run_one() {
  local t0 t1
  rm -rf "$out" && mkdir "$out"
  r_rc=0
  t0=$(now)
  (cd "$out" && /usr/bin/time -v -o "$wd/time.txt" timeout --kill-after=10 "$timeout_s" "${cmd[@]}" \
    >"$out/stdout" 2>"$wd/err.txt") || r_rc=$?
  t1=$(now)
  r_wall=$(elapsed "$t0" "$t1")
  r_kb=$(time_rss_kb "$wd/time.txt" 2>/dev/null || true)
  r_kb=${r_kb:-0}
  r_md5=$(cd "$out" && find . -type f -print0 | LC_ALL=C sort -z | xargs -0 md5sum | md5sum | cut -d' ' -f1)
  rm -rf "$out"
}

# Results, keyed "PAIR|J|SIZE": best wall (s), peak (KiB), status (ok/failed/timeout), digest, note.
declare -A o_wall n_wall o_kb n_kb o_st n_st o_md5 n_md5 o_var n_var o_jd n_jd
# First digest of each binary at each PAIR|SIZE (at the first J), for the -j check.
declare -A o_md5_j n_md5_j

for s in "${sizes[@]}"; do
  d=$wd/in/$s
  for p in "${pairs[@]}"; do
    for j in $(pair_jobs "$p"); do
      k="$p|$j|$s"
      o_st[$k]=ok; n_st[$k]=ok; o_kb[$k]=0; n_kb[$k]=0; o_wall[$k]=; n_wall[$k]=
      o_md5[$k]=; n_md5[$k]=; o_var[$k]=0; n_var[$k]=0; o_jd[$k]=0; n_jd[$k]=0
      pair_cmd "$p" "$new" 1 "$d"
      for f in "${ins[@]}"; do warm "$f"; done
      for ((r = 1; r <= reps; r++)); do
        for side in o n; do
          if [[ $side == o ]]; then bin=$old; label=OLD; else bin=$new; label=NEW; fi
          declare -n W=${side}_wall KB=${side}_kb ST=${side}_st MD=${side}_md5 VAR=${side}_var
          if [[ ${ST[$k]} != ok ]]; then unset -n W KB ST MD VAR; continue; fi
          jj=$j; [[ $j == - ]] && jj=1
          pair_cmd "$p" "$bin" "$jj" "$d"
          run_one
          ((r_kb > KB[$k])) && KB[$k]=$r_kb
          if ((r_rc != 0)); then
            if ((r_rc == 124 || r_rc == 137)); then ST[$k]=timeout; else ST[$k]=failed; fi
            note "$label $p -j $j, $s MiB: ${ST[$k]} (exit $r_rc):"
            tail -5 "$wd/err.txt" | sed 's/^/  /' >&2
            unset -n W KB ST MD VAR
            continue
          fi
          if [[ -z ${W[$k]} ]] || awk -v w="$r_wall" -v b="${W[$k]}" 'BEGIN { exit !(w < b) }'; then W[$k]=$r_wall; fi
          if [[ -z ${MD[$k]} ]]; then MD[$k]=$r_md5; elif [[ ${MD[$k]} != "$r_md5" ]]; then VAR[$k]=1; fi
          unset -n W KB ST MD VAR
          note "$label $p -j $j, $s MiB: run $r/$reps $r_wall s, $((r_kb / 1024)) MiB"
        done
      done
      # the same binary at another thread count
      for side in o n; do
        declare -n MD=${side}_md5 JD=${side}_jd FJ=${side}_md5_j
        if [[ -n ${MD[$k]} ]]; then
          if [[ -z ${FJ[$p|$s]:-} ]]; then FJ[$p|$s]=${MD[$k]}; elif [[ ${FJ[$p|$s]} != "${MD[$k]}" ]]; then JD[$k]=1; fi
        fi
        unset -n MD JD FJ
      done
    done
  done
done

# --- report -----------------------------------------------------------------------------------
first_j=${jobs[0]}
mib() { awk -v b="$1" 'BEGIN { printf "%.1f", b / 1048576 }'; }
printf '\n'
printf 'machine: %s (nproc %s); load average now: %s; %s\n' "$(machine_line)" "$(nproc)" \
  "$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?')" "$(date -u '+%Y-%m-%d %H:%M UTC')"
printf 'old: %s (%s)\n' "${old_version:-?}" "$old"
printf 'new: %s (%s)\n' "${new_version:-?}" "$new"
printf 'runs: best wall time of %s per binary per row, OLD and NEW alternating; peak = largest max RSS of those runs\n' "$reps"
printf '\ninputs (MiB = 1048576 bytes; from %s, pose files made by NEW):\n' "$(basename "${POSEC_BENCH_SRC:-cmu_12_01_walk.bvh}")"
{
  printf 'size|frames|big.bvh MiB|s.json KiB|p.pose.csv MiB|p.pose.json MiB\n'
  for s in "${sizes[@]}"; do
    printf '%s MiB|%s|%s|%s|%s|%s\n' "$s" "${in_frames[$s]}" "$(mib "${in_bvh_bytes[$s]}")" \
      "$(awk -v b="${in_json_bytes[$s]}" 'BEGIN { printf "%.1f", b / 1024 }')" \
      "$(mib "${in_csv_bytes[$s]}")" "$(mib "${in_pjson_bytes[$s]}")"
  done
} | awk -F'|' '{ printf "  %-9s %9s %12s %11s %15s %16s\n", $1, $2, $3, $4, $5, $6 }'

# table 1
{
  for p in "${pairs[@]}"; do
    for j in $(pair_jobs "$p"); do
      for s in "${sizes[@]}"; do
        k="$p|$j|$s"
        notes=()
        [[ ${o_st[$k]} == ok ]] || notes+=("old ${o_st[$k]}")
        [[ ${n_st[$k]} == ok ]] || notes+=("new ${n_st[$k]}")
        if [[ ${o_st[$k]} == ok && ${n_st[$k]} == ok && ${o_md5[$k]} != "${n_md5[$k]}" ]]; then notes+=("bytes differ"); fi
        ((o_var[$k])) && notes+=("old varies")
        ((n_var[$k])) && notes+=("new varies")
        ((o_jd[$k])) && notes+=("old -j$j != -j$first_j")
        ((n_jd[$k])) && notes+=("new -j$j != -j$first_j")
        note_s=$(IFS=,; echo "${notes[*]:-}"); note_s=${note_s//,/, }
        printf '%s|%s|%s|%s|%s|%s|%s|%s|%s|%s\n' "$p" "$j" "$s" "${o_st[$k]}" "${n_st[$k]}" \
          "${o_wall[$k]:-0}" "${n_wall[$k]:-0}" "${o_kb[$k]}" "${n_kb[$k]}" "$note_s"
      done
    done
  done
} | awk -F'|' '
  BEGIN {
    printf "\n%-13s %3s %8s %9s %9s %8s %8s %8s  %s\n", "pair", "-j", "size", "old s", "new s", "new/old", "old MiB", "new MiB", "note"
    printf "%-13s %3s %8s %9s %9s %8s %8s %8s  %s\n", "-------------", "---", "--------", "---------", "---------", "--------", "--------", "--------", "----"
  }
  {
    os = ($4 == "ok") ? sprintf("%.3f", $6) : $4; ns = ($5 == "ok") ? sprintf("%.3f", $7) : $5
    ratio = ($4 == "ok" && $5 == "ok" && $6 > 0) ? sprintf("%.2f", $7 / $6) : "-"
    om = ($8 > 0) ? sprintf("%.1f", $8 / 1024) : "-"; nm = ($9 > 0) ? sprintf("%.1f", $9 / 1024) : "-"
    line = sprintf("%-13s %3s %8s %9s %9s %8s %8s %8s  %s", $1, $2, $3 " MiB", os, ns, ratio, om, nm, $10)
    sub(/ +$/, "", line); print line
  }'
printf '\nnew/old < 1: NEW is faster. MiB: peak resident set size (a failed run: its peak until then).\n'

# table 2
lo=${sizes[0]} hi=${sizes[${#sizes[@]} - 1]}
if [[ $lo == "$hi" ]]; then
  printf '\nmemory flatness: one size only (--sizes with two or more sizes compares them)\n'
else
  printf '\nmemory flatness: peak RSS at %s MiB / at %s MiB (big.bvh %s times the bytes, %s times the frames)\n' "$hi" "$lo" \
    "$(awk -v a="${in_bvh_bytes[$hi]}" -v b="${in_bvh_bytes[$lo]}" 'BEGIN { printf "%.2f", a / b }')" \
    "$(awk -v a="${in_frames[$hi]}" -v b="${in_frames[$lo]}" 'BEGIN { printf "%.2f", a / b }')"
  {
    for p in "${pairs[@]}"; do
      for j in $(pair_jobs "$p"); do
        printf '%s|%s|%s|%s|%s|%s\n' "$p" "$j" "${o_kb[$p|$j|$lo]}" "${o_kb[$p|$j|$hi]}" "${n_kb[$p|$j|$lo]}" "${n_kb[$p|$j|$hi]}"
      done
    done
  } | awk -F'|' -v lo="$lo" -v hi="$hi" '
    function verdict(r) { return (r > 2) ? "holds" : (r <= 1.25) ? "flat" : "grows" }
    function cell(a, b) { return (a > 0 && b > 0) ? sprintf("%5.2f %-5s", b / a, verdict(b / a)) : "    - -" }
    function m(kb) { return (kb > 0) ? sprintf("%.1f", kb / 1024) : "-" }
    BEGIN {
      printf "%-13s %3s %9s %9s  %-11s %9s %9s  %s\n", "pair", "-j", "old " lo, "old " hi, "old ratio", "new " lo, "new " hi, "new ratio"
      printf "%-13s %3s %9s %9s  %-11s %9s %9s  %s\n", "-------------", "---", "---------", "---------", "-----------", "---------", "---------", "-----------"
    }
    {
      line = sprintf("%-13s %3s %9s %9s  %-11s %9s %9s  %s", $1, $2, m($3), m($4), cell($3, $4), m($5), m($6), cell($5, $6))
      sub(/ +$/, "", line); print line
    }'
  printf '\nold N, new N: peak MiB with the N MiB input; ratio: at %s MiB / at %s MiB. flat: <= 1.25 (streams);\n' "$hi" "$lo"
  printf 'holds: > 2 (holds the clip whole, grows with the size); grows: in between. On small sizes the fixed part\n'
  printf 'of the peak (binary, buffers) hides growth: compare sizes far apart (e.g. 10,100).\n'
fi
