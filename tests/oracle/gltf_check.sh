#!/usr/bin/env bash
# oracle.gltf: proves posec's glTF output with tools no one in this project wrote: the Khronos
# glTF-Validator (validate_gltf.mjs) and three.js's GLTFLoader + AnimationMixer
# (three_gltf_positions.mjs), and checks the round trip through posec's own glTF reader.
#
# usage: bash gltf_check.sh POSEC_BINARY SOURCE_DIR
#
# Inputs: samples/arm (+ wave.pose.json), samples/humanoid (+ walk.pose.json), samples/showcase
# (+ sweep.pose.json: every joint type, shear/scale/volume joints written as split nodes),
# SOURCE_DIR/samples/**/*.bvh and ${POSEC_TEST_DATA:-SOURCE_DIR/../shared/data/bvh}/*.bvh. For each:
#
#   ref     posec compile IN --csv positions -o - --to csv, times metres per unit of the source
#           (posec info --json: units.length; BVH cm unless --bvh-units) and --scale: the truth
#   write   posec compile IN -o out.glb, -o out.gltf (external out.bin); for the samples also
#           --buffers embed (embed.gltf), --mesh none (none.glb), --up z (zup.glb, compared with
#           ref turned (x, y, z) → (x, z, −y)), --mesh boxes (boxes.glb, skeleton JSON only); for arm, two pose files (clips.glb: wave.pose.json and a copy of
#           wave.pose.csv, two animations, both checked); for samples/bvh/odd_forms.bvh,
#           --bvh-units in --scale 2 (units.glb, compared with ref x 0.0254 x 2)
#   valid   node validate_gltf.mjs on every file written: 0 errors and 0 warnings
#   three   node three_gltf_positions.mjs on out.glb (on every file written, for the samples),
#           compared with ref by compare_positions.mjs --tol 1e-5 (max |Δ| <= 1e-5 x skeleton height)
#   reader  posec convert out.glb -o - --to csv --csv positions, compared with ref (1e-5), and
#           posec convert out.glb -o back.bvh (written in centimetres, as posec reads BVH);
#           posec compile back.bvh --csv positions --length-unit m, compared with ref (1e-5):
#           BVH → GLB → BVH. A skeleton with scale, scale3, volume, shear or
#           custom joints cannot be written as BVH (README): there, posec refusing back.bvh for one
#           of those joints is expected and noted (refusing it for any other joint is a failure); a
#           reader that is missing or fails is a failure, never a skip.
#
# A BVH whose Frames: line disagrees with its motion lines makes posec exit 2, as it must (the line
# says so); it is then read with --trust-frame-data throughout.
#
# One line per input (frames, joints, files validated, the largest max |Δ|/H of the three.js
# comparisons and of each reader comparison), then the
# reasons and details of a failure (validator messages with their JSON pointers, compare output,
# posec's and three's stderr). Ends with "N passed, N failed". Exit 0 when none failed, 1
# otherwise, 77 (skipped) when node, tests/oracle/node_modules (three, gltf-validator) or the data
# folder is missing, 2 on bad usage.
# POSEC_ORACLE_KEEP=DIR keeps every input's files in DIR/NAME/; POSEC_ORACLE_ONLY=GLOB checks only
# the inputs whose name matches GLOB (e.g. 'samples/*').

set -u

if [ $# -ne 2 ]; then
  echo "usage: bash gltf_check.sh POSEC_BINARY SOURCE_DIR" >&2
  exit 2
fi
posec=$1
src=$(cd "$2" 2>/dev/null && pwd) || { echo "gltf_check: no folder $2" >&2; exit 2; }
here="$src/tests/oracle"
tol=1e-5

node=$(command -v node || command -v nodejs || true)
if [ -z "$node" ]; then
  echo "node not found: oracle.gltf skipped"
  exit 77
fi
for m in three/examples/jsm/loaders/GLTFLoader.js gltf-validator/package.json; do
  if [ ! -f "$here/node_modules/$m" ]; then
    echo "node_modules/$m missing (run npm ci in tests/oracle): oracle.gltf skipped"
    exit 77
  fi
done
data=${POSEC_TEST_DATA:-$src/../shared/data/bvh}
if [ ! -d "$data" ]; then
  echo "no BVH data folder $data (set POSEC_TEST_DATA): oracle.gltf skipped"
  exit 77
fi
data=$(cd "$data" && pwd)
if [ ! -x "$posec" ]; then
  echo "gltf_check: posec binary $posec is not executable" >&2
  exit 2
fi
posec=$(cd "$(dirname "$posec")" && pwd)/$(basename "$posec")

work=$(mktemp -d "${TMPDIR:-/tmp}/posec_gltf.XXXXXX") || exit 2
trap 'rm -rf "$work"' EXIT
keep=${POSEC_ORACLE_KEEP:-}
[ -n "$keep" ] && { mkdir -p "$keep" && keep=$(cd "$keep" && pwd); }
only=${POSEC_ORACLE_ONLY:-*}

# --- inputs: NAME<TAB>KIND<TAB>SKELETON<TAB>POSE ------------------------------------------------
cases=()
for s in arm:wave humanoid:walk showcase:sweep; do
  d=${s%%:*}
  cases+=("samples/$d"$'\t'json$'\t'"$src/samples/$d/$d.skeleton.json"$'\t'"$src/samples/$d/${s#*:}.pose.json")
done
while IFS= read -r -d '' f; do
  cases+=("${f#"$src"/}"$'\t'sample-bvh$'\t'"$f"$'\t')
done < <([ -d "$src/samples" ] && find "$src/samples" -type f -name '*.bvh' -print0 | sort -z)
while IFS= read -r -d '' f; do
  cases+=("${f#"$data"/}"$'\t'bvh$'\t'"$f"$'\t')
done < <(find "$data" -maxdepth 1 -type f -name '*.bvh' -print0 | sort -z)

# --- helpers -----------------------------------------------------------------------------------
metres_per() {
  case $1 in
    m) echo 1 ;; cm) echo 0.01 ;; mm) echo 0.001 ;; in) echo 0.0254 ;; ft) echo 0.3048 ;; *) echo "" ;;
  esac
}
# Multiplies x, y, z (the last three fields; the joint name before them may be quoted) by $1.
scale_csv() {
  awk -v s="$1" 'NR == 1 { print; next }
    { if (!match($0, /,[^,]*,[^,]*,[^,]*$/)) { print; next }
      head = substr($0, 1, RSTART - 1); split(substr($0, RSTART + 1), v, ",")
      printf "%s,%.17g,%.17g,%.17g\n", head, v[1] * s, v[2] * s, v[3] * s }'
}
# Turns Z-up positions into glTF's Y-up, as --up z does at the roots: (x, y, z) → (x, z, −y).
zup_csv() {
  awk 'NR == 1 { print; next }
    { if (!match($0, /,[^,]*,[^,]*,[^,]*$/)) { print; next }
      head = substr($0, 1, RSTART - 1); split(substr($0, RSTART + 1), v, ",")
      printf "%s,%.17g,%.17g,%.17g\n", head, v[1], v[3], -v[2] }'
}
# The lines of a file, indented, at most $2 (default 24) of them.
indent() { sed -e 's/\r$//' -e "s|$work/case/||g" -e 's/^/      /' "$1" | head -n "${2:-24}"; }
first_line() { sed -n "1{s/^posec: //;s|$dir/||g;p;q}" "$1"; }

reasons=()
details=()   # files to print under a failure, as "LABEL|FILE"
stats=()
fail() { reasons+=("$1"); [ $# -ge 2 ] && details+=("$2|$3"); }

# compare CATEGORY LABEL A B: compare_positions.mjs A B; keeps the largest max/H per CATEGORY (for
# the status line) and adds a reason on failure.
declare -A cat_max cat_n
cats=()
compare() {
  local cat=$1 label=$2 a=$3 b=$4 out="$work/cmp.$2.out" summary ratio missing
  # glTF stores keyframes as float32: a point also passes within a few float32 steps of itself.
  "$node" "$here/compare_positions.mjs" --float32 --tol "$tol" "$a" "$b" > "$out" 2>&1
  local crc=$?
  summary=$(grep '^summary: ' "$out" | tail -n 1)
  ratio=$(sed -n 's/.* ratio=\([^ ]*\) .*/\1/p' <<< "$summary")
  if [ -z "${cat_n[$cat]:-}" ]; then
    cats+=("$cat")
    cat_n[$cat]=0
    cat_max[$cat]=0
  fi
  cat_n[$cat]=$((cat_n[$cat] + 1))
  cat_max[$cat]=$(awk -v a="${cat_max[$cat]}" -v b="${ratio:-NaN}" 'BEGIN {
    if (a == "-" || b !~ /^[0-9.eE+-]+$/) print "-"; else print (b + 0 > a + 0 ? b : a) }')
  if [ $crc -ne 0 ]; then
    missing=$(sed -n 's/.* missing=\([0-9]*\) .*/\1/p' <<< "$summary")
    local why=""
    [ "${missing:-0}" != 0 ] && why="$missing (frame, joint) on one side only"
    if [ -n "$ratio" ] && ! "$node" -e "process.exit(Number(process.argv[1]) <= Number(process.argv[2]) ? 0 : 1)" "$ratio" "$tol"; then
      why="${why:+$why, }max/H $ratio > $tol"
    fi
    fail "$label: ${why:-compare exited $crc}" "compare $label" "$out"
  fi
  return $crc
}

echo "glTF oracle: gltf-validator $("$node" -p 'require(process.argv[1]).version' "$here/node_modules/gltf-validator/package.json" 2>/dev/null)," \
     "three.js $("$node" -p 'require(process.argv[1]).version' "$here/node_modules/three/package.json" 2>/dev/null)," \
     "tolerance max |Δ| <= $tol x skeleton height (metres), data: $data"
passed=0
failed=0
for c in "${cases[@]}"; do
  IFS=$'\t' read -r name kind skel pose <<< "$c"
  # shellcheck disable=SC2053
  [[ $name == $only ]] || continue
  reasons=() details=() stats=() notes=() cats=()
  cat_max=() cat_n=()
  dir="$work/case"
  rm -rf "$dir" && mkdir -p "$dir"
  inputs=("$skel")
  [ -n "$pose" ] && inputs+=("$pose")
  opts=()

  # ref: posec's own positions, then in metres.
  "$posec" compile "${inputs[@]}" --csv positions -o - --to csv > "$dir/src.csv" 2> "$dir/posec.err"
  prc=$?
  if [ $prc -eq 2 ] && grep -q '"Frames: [0-9]*" but the file has' "$dir/posec.err"; then
    notes+=("rejected by default, as it must be: $(first_line "$dir/posec.err" | sed 's/^error: //'); read with --trust-frame-data")
    opts=(--trust-frame-data)
    "$posec" compile "${inputs[@]}" "${opts[@]}" --csv positions -o - --to csv > "$dir/src.csv" 2> "$dir/posec.err"
    prc=$?
  fi
  if [ $prc -ne 0 ]; then
    fail "posec compile --csv positions exited $prc" "posec" "$dir/posec.err"
  fi
  "$posec" info --json "$skel" > "$dir/info.json" 2> "$dir/info.err"
  unit=$("$node" -e 'const j = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8")); console.log(j.units.length)' "$dir/info.json" 2>/dev/null)
  # Joints that BVH cannot hold (their types, then their names one a line).
  nobvh=$("$node" -e 'const j = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
    const bad = j.joints.filter((x) => /^(scale|scale3|volume|shear|custom)$/.test(x.type));
    console.log([...new Set(bad.map((x) => x.type))].join(",")); for (const x of bad) console.log(x.name)' "$dir/info.json" 2>/dev/null)
  types=$(head -n 1 <<< "$nobvh")
  factor=$(metres_per "$unit")
  [ -z "$factor" ] && fail "posec info --json gives no known length unit (\"$unit\")" "posec info" "$dir/info.err"
  scale_csv "${factor:-1}" < "$dir/src.csv" > "$dir/ref.csv"
  frames=$(tail -n 1 "$dir/src.csv" | cut -d, -f1)
  frames=$(( ${frames:-0} + 1 ))
  joints=$(awk -F, 'NR > 1 && $1 == 0' "$dir/src.csv" | wc -l)

  # write: the glTF files (NAME<TAB>options; several pose files for clips.glb).
  writes=("out.glb" "out.gltf")
  case $kind in
    json) writes+=("embed.gltf"$'\t'"--buffers embed" "none.glb"$'\t'"--mesh none" "boxes.glb"$'\t'"--mesh boxes"
                   "zup.glb"$'\t'"--up z") ;;
    sample-bvh) writes+=("embed.gltf"$'\t'"--buffers embed" "none.glb"$'\t'"--mesh none" "zup.glb"$'\t'"--up z") ;;
  esac
  [ "$name" = samples/arm ] && writes+=("clips.glb"$'\t'"@clips")
  [ "$name" = samples/bvh/odd_forms.bvh ] && writes+=("units.glb"$'\t'"--bvh-units in --scale 2")
  written=()
  writer_missing=""
  for w in "${writes[@]}"; do
    IFS=$'\t' read -r out wopts <<< "$w"
    args=("${inputs[@]}")
    if [ "$wopts" = "@clips" ]; then
      # A second clip, under another file name (animations are named after the files).
      cp "${pose%.json}.csv" "$dir/second.pose.csv"
      args+=("$dir/second.pose.csv")
      wopts=""
    fi
    # shellcheck disable=SC2086
    "$posec" compile "${args[@]}" "${opts[@]}" $wopts -o "$dir/$out" > /dev/null 2> "$dir/write.$out.err"
    wrc=$?
    if [ $wrc -ne 0 ]; then
      if grep -qi 'unknown output format' "$dir/write.$out.err"; then
        writer_missing=1
        fail "glTF writer not available: posec compile -o $out: $(first_line "$dir/write.$out.err")"
        break
      fi
      fail "posec compile ${wopts:+$wopts }-o $out exited $wrc" "posec -o $out" "$dir/write.$out.err"
      continue
    fi
    if [ ! -s "$dir/$out" ]; then
      fail "posec compile -o $out exited 0 but wrote no file"
      continue
    fi
    if [ "$out" = out.gltf ] && [ ! -s "$dir/out.bin" ]; then
      fail "posec compile -o out.gltf wrote no out.bin beside it (--buffers external is the default)"
    fi
    [ -s "$dir/write.$out.err" ] && notes+=("posec -o $out: $(first_line "$dir/write.$out.err")")
    written+=("$out")
  done

  if [ ${#written[@]} -gt 0 ]; then
    # valid: the Khronos validator, on every file written.
    (cd "$dir" && "$node" "$here/validate_gltf.mjs" --max-messages 40 "${written[@]}") > "$dir/validate.out" 2>&1
    vrc=$?
    vbad=$(grep -c ': [0-9]* errors, [0-9]* warnings, .* FAIL\|^[^ ].*: FAIL' "$dir/validate.out")
    stats+=("valid $(( ${#written[@]} - vbad ))/${#written[@]}")
    if [ $vrc -ne 0 ]; then
      fail "validator: $vbad of ${#written[@]} files with errors or warnings" "validator" "$dir/validate.out"
    fi

    # three: positions of out.glb (every file, for the samples) against ref.
    for out in "${written[@]}"; do
      case $kind:$out in
        bvh:out.glb | json:* | sample-bvh:*) ;;
        *) continue ;;
      esac
      anims=(0)
      [ "$out" = clips.glb ] && anims=(0 1)
      for anim in "${anims[@]}"; do
        label="three:${out}"
        [ ${#anims[@]} -gt 1 ] && label="$label#$anim"
        ref="$dir/ref.csv"
        if [ "$out" = units.glb ]; then
          scale_csv "$(awk -v a="$(metres_per in)" 'BEGIN { printf "%.17g", a * 2 }')" < "$dir/src.csv" > "$dir/ref.units.csv"
          ref="$dir/ref.units.csv"
        elif [ "$out" = zup.glb ]; then
          zup_csv < "$dir/ref.csv" > "$dir/ref.zup.csv"
          ref="$dir/ref.zup.csv"
        fi
        "$node" "$here/three_gltf_positions.mjs" "$dir/$out" "$anim" > "$dir/three.$out.$anim.csv" 2> "$dir/three.$out.$anim.err"
        trc=$?
        if [ $trc -ne 0 ]; then
          fail "$label: three.js oracle exited $trc" "three.js $out" "$dir/three.$out.$anim.err"
          [ -s "$dir/three.$out.$anim.csv" ] || continue
        elif [ -s "$dir/three.$out.$anim.err" ]; then
          notes+=("three.js $out: $(sed -n '1{s/^three_gltf_positions: note: //;p;q}' "$dir/three.$out.$anim.err")")
        fi
        compare three "$label" "$ref" "$dir/three.$out.$anim.csv"
      done
    done
  fi

  # reader: glTF → positions, and glTF → BVH → positions.
  if [ -s "$dir/out.glb" ]; then
    "$posec" convert "$dir/out.glb" --csv positions -o - --to csv > "$dir/back_direct.csv" 2> "$dir/back_direct.err"
    rrc=$?
    if [ $rrc -ne 0 ]; then
      if grep -qi 'unknown\|not .*support\|glb\|gltf\|syntax error' "$dir/back_direct.err"; then
        fail "reader not available: posec convert out.glb --csv positions exited $rrc: $(first_line "$dir/back_direct.err")"
      else
        fail "posec convert out.glb --csv positions exited $rrc" "posec convert" "$dir/back_direct.err"
      fi
      stats+=("reader:csv -")
    else
      compare reader:csv "reader:csv" "$dir/ref.csv" "$dir/back_direct.csv"
      "$posec" convert "$dir/out.glb" -o "$dir/back.bvh" > /dev/null 2> "$dir/back_bvh.err"
      brc=$?
      if [ $brc -ne 0 ]; then
        refused=$(sed -n 's/.*joint "\([^"]*\)".*/\1/p;q' "$dir/back_bvh.err")
        if [ -n "$types" ] && [ -n "$refused" ] && tail -n +2 <<< "$nobvh" | grep -qxF -- "$refused"; then
          notes+=("BVH cannot hold its $types joints: posec convert out.glb -o back.bvh refused, as expected: $(first_line "$dir/back_bvh.err")")
        elif [ -n "$types" ]; then
          fail "posec convert out.glb -o back.bvh refused joint \"$refused\", which is not a $types joint in the source" \
            "posec convert -o back.bvh" "$dir/back_bvh.err"
        else
          fail "posec convert out.glb -o back.bvh exited $brc" "posec convert -o back.bvh" "$dir/back_bvh.err"
        fi
      else
        "$posec" compile "$dir/back.bvh" --csv positions --length-unit m -o - --to csv > "$dir/back.csv" 2> "$dir/back.err"
        crc=$?
        if [ $crc -ne 0 ]; then
          fail "posec compile back.bvh exited $crc" "posec compile back.bvh" "$dir/back.err"
        else
          compare reader:bvh "reader:bvh" "$dir/ref.csv" "$dir/back.csv"
        fi
      fi
    fi
  elif [ -z "$writer_missing" ]; then
    fail "no out.glb to read back"
  fi

  line=$(printf 'frames %s, joints %s' "$frames" "$joints")
  for s in "${stats[@]}"; do line="$line, $s"; done
  for k in "${cats[@]}"; do
    if [ "${cat_n[$k]}" -gt 1 ]; then line="$line, $k ${cat_max[$k]} (max of ${cat_n[$k]})"
    else line="$line, $k ${cat_max[$k]}"; fi
  done
  if [ ${#reasons[@]} -eq 0 ]; then
    printf '%-52s %s  ok\n' "$name" "$line"
    passed=$((passed + 1))
  else
    printf '%-52s %s  FAIL\n' "$name" "$line"
    for r in "${reasons[@]}"; do echo "    - $r"; done
    for d in "${details[@]}"; do
      echo "    ${d%%|*}:"
      f=${d#*|}
      if [[ $f == *validate.out ]]; then
        grep -v '^  validator \|^  \(info\|hint\) ' "$f" | grep -v ': 0 errors, 0 warnings, .* ok$' | indent /dev/stdin 60
      elif [[ $f == *cmp.*.out ]]; then
        grep -v '^summary: ' "$f" | indent /dev/stdin
      else
        indent "$f"
      fi
    done
    failed=$((failed + 1))
  fi
  for n in "${notes[@]}"; do echo "    note: $n"; done
  if [ -n "$keep" ]; then
    mkdir -p "$keep/$name" && cp -r "$dir"/. "$keep/$name/"
  fi
done

echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
