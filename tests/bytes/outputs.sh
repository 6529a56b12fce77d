#!/usr/bin/env bash
# Byte manifest of posec's outputs: runs POSEC over a matrix of inputs x output formats x option
# sets and writes, for every file a run produces, a line `<sha256>  <case-id>/<file>`.
#
# usage: bash outputs.sh POSEC DATA_DIR OUT_MANIFEST [--only samples|real]
#
#   POSEC         the posec binary to run
#   DATA_DIR      the real BVH folder (every *.bvh in it is an input of the `real` set); not read
#                 for --only samples. POSEC_TEST_DATA is NOT looked at here: check.sh resolves it.
#   OUT_MANIFEST  written: the header `# simd: TARGET`, then the lines sorted by case id and file
#                 (LC_ALL=C), so that a diff shows related cases together
#   --only        one set (default: both, in one manifest)
# `bash outputs.sh --print-simd POSEC` prints the header line only (check.sh's skip test).
#
# Case ids: `<set>/<input>/<format>/<options>`, e.g. `real/cmu_12_01_walk/glb/j=2`, where
#   set      samples (samples/, tests/bytes/inputs/, inputs derived from them with POSEC itself and
#            one generated 64 MiB BVH) or real (DATA_DIR/*.bvh)
#   format   csv (world matrices), positions (--csv positions), glb, gltf (.gltf + .bin), gltf-embed
#            (--buffers embed), bvh, json (skeleton only), json-csv / json-json (skeleton JSON +
#            --poses out.pose.csv / .json), stdout-csv / stdout-glb (-o - --to ...), info /
#            info-json (`posec info [--json]`), batch-* (--out-dir out)
#   options  the extra options, leading dashes dropped, `=` before a value, `,` between them
#            (`default`: none), e.g. `j=2,resample=30`
# Files: out.csv, out.glb, out.gltf + out.bin, out.json + out.pose.csv, out.glb.d (--depfile),
# out/NAME (batch), `stdout` and `stderr` when not empty. A run that exits non-zero is recorded as
# `<case-id>/exit-<status>` with the sha256 of its standard error (and any file it left).
#
# Each run gets a fresh working folder holding `in`, a link to the folder of inputs (links named
# as the originals), and names its inputs `in/NAME` and its outputs `out.EXT`, so that no absolute
# path reaches an output (clip and animation names come from file stems; depfiles and messages
# name the inputs as given). Real BVH files bigger than 1 MB stream (compile's reader thread) when
# -j is not 1, hence -j 1 and -j 2 on each; a BVH of 64 MiB or more always streams (the generated
# one). A real file whose Frames: count disagrees with its motion lines (as `posec validate` says)
# is read with --trust-frame-data, which then shows in its option names, plus a few cases without.
#
# SIMD header: bits of the batched FK path may differ between instruction sets, so the header
# records the one `posec --version` names (posec::fk_simd_target(), "posec 0.1.0 (FK: AVX2)").
set -euo pipefail
export LC_ALL=C

simd_target() {
  local version
  version=$("$1" --version)
  version=${version##*(FK: }
  echo "$(uname -m)/${version%)}"
}

usage() {
  echo "usage: bash outputs.sh POSEC DATA_DIR OUT_MANIFEST [--only samples|real]" >&2
  exit 2
}
if [ $# -eq 2 ] && [ "$1" = --print-simd ]; then
  echo "# simd: $(simd_target "$2")"
  exit 0
fi
[ $# -eq 3 ] || [ $# -eq 5 ] || usage
only=all
if [ $# -eq 5 ]; then
  [ "$4" = --only ] || usage
  case $5 in samples | real) only=$5 ;; *) usage ;; esac
fi
[ -x "$1" ] || { echo "outputs.sh: $1 is not an executable" >&2; exit 2; }
posec=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
data=$2
manifest=$3
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
src=$(cd "$here/../.." && pwd)
if [ $only != samples ]; then
  [ -d "$data" ] || { echo "outputs.sh: no data folder $data" >&2; exit 2; }
  data=$(cd "$data" && pwd)
fi

if command -v sha256sum >/dev/null; then
  sha() { sha256sum "$1" | cut -d' ' -f1; }
else
  sha() { shasum -a 256 "$1" | cut -d' ' -f1; }
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/posec-bytes.XXXXXX")
trap 'rm -rf "$work"' EXIT
in=$work/in
mkdir "$in"
body=$work/body
: >"$body"
cases=0
pre=""

# The inputs: links named as the originals.
link() { ln -s "$1" "$in/${2:-$(basename "$1")}"; }

# emit FILE ID: one manifest line.
emit() { printf '%s  %s\n' "$(sha "$1")" "$2" >>"$body"; }

# run_case ID ARG...: runs posec ARG... in a fresh folder and records what it wrote.
run_case() {
  local id=$1 status=0 file
  shift
  rm -rf "$work/run"
  mkdir "$work/run"
  ln -s ../in "$work/run/in"
  (cd "$work/run" && exec "$posec" "$@" <"/dev/null" >"$work/stdout" 2>"$work/stderr") || status=$?
  cases=$((cases + 1))
  if [ $status -ne 0 ]; then
    emit "$work/stderr" "$id/exit-$status"
  elif [ -s "$work/stderr" ]; then
    emit "$work/stderr" "$id/stderr"
  fi
  if [ -s "$work/stdout" ]; then emit "$work/stdout" "$id/stdout"; fi
  while IFS= read -r file; do
    emit "$work/run/$file" "$id/$file"
  done < <(cd "$work/run" && find . -path ./in -prune -o -type f -print | sed 's|^\./||' | sort)
}

# The name of an option set: `--mesh boxes -j 2` → `mesh=boxes,j=2`; none → `default`.
optname() {
  local name="" token
  while [ $# -gt 0 ]; do
    token=${1#-}
    token=${token#-}
    shift
    if [ $# -gt 0 ] && [[ $1 != -* ]]; then
      token+="=$1"
      shift
    fi
    name+=${name:+,}$token
  done
  echo "${name:-default}"
}

# each BASE FORMAT INPUT...: one case per option set in the array `sets` (a set is split at
# spaces; "" is no options) after the options in `pre`, posec's inputs INPUT... and the output
# FORMAT.
each() {
  local base=$1 format=$2 set command=compile
  shift 2
  local -a out=() opts=()
  case $format in
    csv) out=(-o out.csv) ;;
    positions) out=(-o out.csv --csv positions) ;;
    glb) out=(-o out.glb) ;;
    gltf) out=(-o out.gltf) ;;
    gltf-embed) out=(-o out.gltf --buffers embed) ;;
    bvh) command=convert out=(-o out.bvh) ;;
    json) command=convert out=(-o out.json) ;;
    json-csv) command=convert out=(-o out.json --poses out.pose.csv) ;;
    json-json) command=convert out=(-o out.json --poses out.pose.json) ;;
    stdout-csv) out=(-o - --to csv) ;;
    stdout-glb) out=(-o - --to glb) ;;
    batch-compile-*) out=(--out-dir out --to "${format#batch-compile-}") ;;
    batch-convert-*) command=convert out=(--out-dir out --to "${format#batch-convert-}") ;;
    *) echo "outputs.sh: unknown format $format" >&2; exit 2 ;;
  esac
  for set in "${sets[@]}"; do
    read -ra opts <<<"$pre $set"
    run_case "$base/$format/$(optname ${opts[@]+"${opts[@]}"})" "$command" "$@" "${out[@]}" ${opts[@]+"${opts[@]}"}
  done
}

# info BASE FILE [READ OPTION...]: `posec info` and `posec info --json`.
info() {
  local base=$1 file=$2
  shift 2
  run_case "$base/info/$(optname "$@")" info "$file" "$@"
  run_case "$base/info-json/$(optname "$@")" info --json "$file" "$@"
}

# The option sets of the samples, per output format.
csv_sets=("" "-j 1" "-j 2" "--precision 4" "--length-unit mm" "--length-unit ft" "--fps 25" "--resample 50"
  "--limits warn" "--limits error" "--limits ignore")
positions_sets=("" "-j 1" "--precision 4" "--length-unit cm" "--resample 50")
glb_sets=("" "-j 1" "-j 2" "--mesh boxes" "--mesh none" "--keep-constant" "--bind-frame 1" "--up z" "--scale 2"
  "--name Wave" "--resample 50" "--fps 50" "--no-split" "--limits ignore" "--depfile"
  "--up z --scale 0.01 --mesh boxes --keep-constant")
gltf_sets=("" "--mesh boxes" "--keep-constant")
gltf_embed_sets=("" "--mesh none")
bvh_sets=("" "--euler-order xyz" "--euler-order zxy" "--bvh-units m" "--bvh-units mm" "--precision 6" "--resample 50"
  "--fps 25" "--length-unit m" "--limits ignore")
json_sets=("")
json_csv_sets=("" "--length-unit mm" "--precision 6" "--resample 50" "--fps 60" "--limits ignore")
json_json_sets=("" "--length-unit cm" "--precision 6")
stdout_csv_sets=("" "--csv positions")
stdout_glb_sets=("")

# all_formats BASE INPUT...: every format with its option sets.
all_formats() {
  local base=$1 format var
  shift
  for format in csv positions glb gltf gltf-embed bvh json json-csv json-json stdout-csv stdout-glb; do
    var=${format//-/_}_sets[@]
    sets=("${!var}")
    each "$base" "$format" "$@"
  done
}

# in_posec ARG...: posec run from the work folder, for inputs derived from others.
in_posec() { (cd "$work" && "$posec" -q "$@" </dev/null >/dev/null); }

samples() {
  local s=samples base
  for file in "$src"/samples/*/*.skeleton.json "$src"/samples/*/*.pose.* "$src"/samples/bvh/*.bvh \
    "$here"/inputs/*; do
    link "$file"
  done
  # Inputs derived from those with the posec under test (their bytes are cases of their own too).
  in_posec compile in/humanoid.skeleton.json in/walk.pose.csv -o in/humanoid_walk.glb
  in_posec compile in/humanoid.skeleton.json in/walk.pose.csv in/walk.pose.json -o in/humanoid_two.glb
  in_posec compile in/showcase.skeleton.json in/sweep.pose.json -o in/showcase_sweep.gltf
  in_posec compile in/odd_forms.bvh -o in/odd_forms.glb
  in_posec convert in/odd_forms.bvh -o in/odd_forms.skeleton.json --poses in/odd_forms.pose.csv
  in_posec convert in/humanoid_walk.glb -o in/humanoid_walk_glb.skeleton.json --poses in/humanoid_walk_glb.pose.csv

  local -a inputs
  for base in arm:wave humanoid:walk showcase:sweep; do
    local skel=${base%%:*} clip=${base#*:}
    info "$s/$skel" "in/$skel.skeleton.json"
    all_formats "$s/$skel" "in/$skel.skeleton.json"
    all_formats "$s/${skel}_${clip}_csv" "in/$skel.skeleton.json" "in/$clip.pose.csv"
    all_formats "$s/${skel}_${clip}_json" "in/$skel.skeleton.json" "in/$clip.pose.json"
  done
  # Values outside the limits (tests/bytes/inputs): each --limits policy on every format.
  for format in csv positions glb bvh json-csv json-json; do
    sets=("" "--limits clamp" "--limits warn" "--limits error" "--limits ignore" "-q")
    each "$s/arm_outside" $format in/arm.skeleton.json in/arm_outside.pose.csv
  done
  # Several pose files: one animation each in glTF, refused by the one-clip formats.
  inputs=(in/humanoid.skeleton.json in/walk.pose.csv in/walk.pose.json)
  sets=("" "-j 1" "--keep-constant" "--bind-frame 1" "--resample 50" "--name Walk" "-q")
  each "$s/humanoid_walk_twice" glb "${inputs[@]}"
  sets=("" "--buffers embed")
  each "$s/humanoid_walk_twice" gltf "${inputs[@]}"
  sets=("")
  for format in csv bvh json-csv; do each "$s/humanoid_walk_twice" $format "${inputs[@]}"; done
  inputs=(in/arm.skeleton.json in/wave.pose.csv in/arm_outside.pose.csv in/wave.pose.json)
  sets=("" "--limits ignore" "--mesh boxes --keep-constant")
  each "$s/arm_wave_three" glb "${inputs[@]}"

  # The BVH sample, with the BVH reader's options; its own poses back onto it.
  info "$s/odd_forms" in/odd_forms.bvh
  info "$s/odd_forms" in/odd_forms.bvh --no-end-sites
  all_formats "$s/odd_forms" in/odd_forms.bvh
  sets=("--bvh-position add" "--bvh-units in" "--bvh-units ft" "--no-end-sites" "--trust-frame-data"
    "--bvh-position add --no-end-sites -j 1")
  for format in csv positions glb bvh json-csv; do each "$s/odd_forms" $format in/odd_forms.bvh; done
  sets=("" "-j 1" "--bvh-units m")
  for format in csv glb bvh; do
    each "$s/odd_forms_pose_csv" $format in/odd_forms.bvh in/odd_forms.pose.csv
    each "$s/odd_forms_json_pose_csv" $format in/odd_forms.skeleton.json in/odd_forms.pose.csv
  done

  # glTF inputs (written above by the posec under test).
  for base in humanoid_walk.glb humanoid_two.glb showcase_sweep.gltf odd_forms.glb; do
    info "$s/$base" "in/$base"
    sets=("" "--resample 30" "--fps 60")
    for format in csv positions glb gltf bvh json-csv json-json; do each "$s/$base" $format "in/$base"; done
  done
  sets=("--animation 1" "--animation walk_2" "--animation 0 --resample 45" "--root spine" "--animation 2")
  for format in csv bvh; do each "$s/humanoid_two.glb" $format in/humanoid_two.glb; done
  sets=("" "--keep-constant")
  for format in csv glb; do each "$s/humanoid_walk.glb_pose_csv" $format in/humanoid_walk.glb in/humanoid_walk_glb.pose.csv; done

  # Batches (--out-dir), one skeleton for several pose files (compile) and several inputs (convert).
  inputs=(in/arm.skeleton.json in/wave.pose.csv in/arm_outside.pose.csv)
  sets=("" "-j 1" "-j 2 --depfile" "--fail-fast --limits error" "--limits error")
  for format in batch-compile-csv batch-compile-glb batch-compile-bvh; do each "$s/arm_batch" $format "${inputs[@]}"; done
  inputs=(in/odd_forms.bvh in/humanoid_walk.glb in/arm.skeleton.json in/showcase_sweep.gltf)
  sets=("" "-j 1" "-j 2 --depfile")
  for format in batch-convert-bvh batch-convert-glb batch-convert-csv; do each "$s/convert_batch" $format "${inputs[@]}"; done

  # A BVH of 64 MiB and more streams whatever -j says.
  {
    printf 'HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n'
    printf ' JOINT Spine\n {\n  OFFSET 0 10 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 5 0\n  }\n }\n}\n'
    printf 'MOTION\nFrames: 1600000\nFrame Time: 0.01\n'
    awk 'BEGIN { for (i = 0; i < 1600000; i++) printf "%d.5 90.25 %d.125 %d.5 -2.5 3.25 %d.75 5.5 -6.5\n", i % 97, i % 89, i % 61 - 30, i % 23 }'
  } >"$in/generated_64mb.bvh"
  if [ "$(wc -c <"$in/generated_64mb.bvh")" -lt $((64 << 20)) ]; then
    echo "outputs.sh: the generated BVH is under 64 MiB" >&2
    exit 2
  fi
  sets=("-j 1" "-j 2")
  for format in positions glb; do each "$s/generated_64mb" $format in/generated_64mb.bvh; done
  rm -f "$in/generated_64mb.bvh"
}

real() {
  local s=real file name trust
  for file in "$data"/*.bvh; do
    [ -e "$file" ] || continue
    name=$(basename "$file" .bvh)
    link "$file"
    pre=""
    trust=$(cd "$work" && "$posec" validate "in/$name.bvh" 2>&1 </dev/null || true)
    if [[ $trust == *--trust-frame-data* ]]; then
      sets=("-j 1" "-j 2")
      for format in csv glb; do each "$s/$name" $format "in/$name.bvh"; done
      pre=--trust-frame-data
    fi
    info "$s/$name" "in/$name.bvh"
    sets=("-j 1" "-j 2" "-j 2 --precision 6" "-j 2 --fps 60" "-j 2 --bvh-position add")
    each "$s/$name" csv "in/$name.bvh"
    sets=("-j 1" "-j 2" "-j 2 --length-unit m")
    each "$s/$name" positions "in/$name.bvh"
    sets=("-j 1" "-j 2" "-j 2 --resample 30" "-j 2 --bind-frame 1" "-j 2 --up z --mesh boxes --keep-constant")
    each "$s/$name" glb "in/$name.bvh"
    sets=("-j 2")
    each "$s/$name" gltf "in/$name.bvh"
    each "$s/$name" gltf-embed "in/$name.bvh"
    each "$s/$name" json-json "in/$name.bvh"
    sets=("-j 1" "-j 2 --euler-order zxy" "-j 2 --bvh-units m")
    each "$s/$name" bvh "in/$name.bvh"
    sets=("-j 1" "-j 2 --length-unit m")
    each "$s/$name" json-csv "in/$name.bvh"
  done
}

case $only in
  samples) samples ;;
  real) real ;;
  all) samples; real ;;
esac

duplicates=$(cut -d' ' -f3- "$body" | sort | uniq -d | head -5)
if [ -n "$duplicates" ]; then
  echo "outputs.sh: case files listed twice:" >&2
  echo "$duplicates" >&2
  exit 2
fi
{
  bash "${BASH_SOURCE[0]}" --print-simd "$posec"
  sort -b -k2,2 "$body"
} >"$work/manifest"
mv "$work/manifest" "$manifest"
echo "outputs.sh: $cases cases, $(wc -l <"$body") files, in $manifest" >&2
