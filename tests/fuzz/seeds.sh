# Seed corpora for the fuzz targets, from the project's own files. Sourced by tools/fuzz.sh and by
# tests/fuzz/run_regressions.sh (bash).
#
#   posec_fuzz_seeds TARGET OUT_DIR SOURCE_DIR [POSEC_BINARY] [BVH_DATA_DIR]
#
# TARGET is bvh, skeleton_json, pose_json, pose_csv or gltf. The files come from samples/,
# tests/fixtures/ and tests/malformed/ (when present), routed by extension (a file with an extension
# no target claims, such as binary garbage, goes to every target); gltf also gets GLB and .gltf files
# written by POSEC_BINARY from the samples; bvh also gets the real files of BVH_DATA_DIR, trimmed to
# their first 64 KB at a line boundary, with `Frames:` rewritten to the motion lines kept (so that a
# trimmed file still reads); gltf also gets the glTF-Validator's test files (POSEC_GLTF_CORPUS,
# default SOURCE_DIR/../shared/data/gltf-validator) when they are there.

posec_fuzz_seed_max_bytes=65536

# _posec_fuzz_claims TARGET FILE: whether FILE's extension belongs to TARGET.
_posec_fuzz_claims() {
  local target=$1 file=${2,,}
  case "$file" in
    *.bvh) [[ $target == bvh ]] ;;
    *.json) [[ $target == skeleton_json || $target == pose_json || $target == gltf ]] ;;
    *.csv) [[ $target == pose_csv ]] ;;
    *.glb|*.gltf|*.bin) [[ $target == gltf ]] ;;
    *.md|*.tsv|*.txt|*.sh|*.cmake|*.py|*.js|*.mjs|*/.gitattributes|*/.gitignore|*/.gitkeep|*/readme*) return 1 ;;
    *) return 0 ;;  # binary garbage and the like: every reader must refuse it cleanly
  esac
}

# _posec_fuzz_copy FILE OUT_DIR: copies FILE under a name that keeps where it came from.
_posec_fuzz_copy() {
  local file=$1 out=$2 name
  name=${file#./}
  name=${name//\//__}
  cp -- "$file" "$out/$name"
}

# posec_fuzz_trim_bvh IN OUT: the first 64 KB of a BVH, whole lines, Frames: matching what is kept.
posec_fuzz_trim_bvh() {
  local in=$1 out=$2 size
  size=$(wc -c < "$in")
  if (( size <= posec_fuzz_seed_max_bytes )); then
    cp -- "$in" "$out"
    return
  fi
  head -c "$posec_fuzz_seed_max_bytes" -- "$in" | awk '
    { line[NR] = $0 }
    END {
      n = NR - 1                     # the last line is cut short: drop it
      motion = 0; frames_line = 0; count = 0
      for (i = 1; i <= n; i++) {
        if (motion) { if (line[i] !~ /^[ \t\r]*$/) count++; continue }
        if (line[i] ~ /^[ \t]*Frames:/) frames_line = i
        if (line[i] ~ /^[ \t]*Frame Time:/) motion = 1
      }
      for (i = 1; i <= n; i++) {
        if (i == frames_line) {
          cr = (line[i] ~ /\r$/) ? "\r" : ""
          print "Frames: " count cr
        } else {
          print line[i]
        }
      }
    }' > "$out"
}

posec_fuzz_seeds() {
  local target=$1 out=$2 source_dir=$3 posec=${4:-} data=${5:-}
  mkdir -p -- "$out"
  out=$(cd -- "$out" && pwd)
  local dir file
  for dir in samples tests/fixtures tests/malformed; do
    [[ -d $source_dir/$dir ]] || continue
    while IFS= read -r -d '' file; do
      if _posec_fuzz_claims "$target" "$file"; then
        (cd "$source_dir" && _posec_fuzz_copy "$file" "$out")
      fi
    done < <(cd "$source_dir" && find "./$dir" -type f -size -1025k -print0 | sort -z)
  done

  if [[ $target == bvh && -n $data && -d $data ]]; then
    for file in "$data"/*.bvh; do
      [[ -f $file ]] || continue
      posec_fuzz_trim_bvh "$file" "$out/data__$(basename -- "$file")"
    done
  fi

  if [[ $target == gltf && -n $posec && -x $posec ]]; then
    # Small files (the targets read at most 64 KB): no mesh where the clip is long.
    local tmp
    tmp=$(mktemp -d)
    (
      cd "$source_dir" || exit 0
      "$posec" compile samples/arm/arm.skeleton.json samples/arm/wave.pose.csv -o "$tmp/arm_wave.glb" --quiet
      "$posec" compile samples/arm/arm.skeleton.json -o "$tmp/arm_rest_boxes.glb" --mesh boxes --quiet
      "$posec" compile samples/arm/arm.skeleton.json samples/arm/wave.pose.json -o "$tmp/arm_wave_embedded.gltf" \
        --buffers embed --mesh none --quiet
      "$posec" compile samples/humanoid/humanoid.skeleton.json samples/humanoid/walk.pose.json \
        -o "$tmp/humanoid_walk.glb" --mesh none --keep-constant --quiet
      "$posec" compile samples/showcase/showcase.skeleton.json samples/showcase/sweep.pose.csv \
        -o "$tmp/showcase_sweep.glb" --mesh none --quiet
      "$posec" compile samples/showcase/showcase.skeleton.json samples/showcase/sweep.pose.json \
        -o "$tmp/showcase_sweep_embedded.gltf" --buffers embed --mesh none --quiet
      "$posec" compile samples/bvh/odd_forms.bvh -o "$tmp/bvh_odd_forms.glb" --quiet
      "$posec" compile samples/bvh/odd_forms.bvh -o "$tmp/bvh_odd_forms_external.gltf" --mesh none --quiet
    ) < /dev/null > /dev/null 2>&1 || true
    for file in "$tmp"/*.glb "$tmp"/*.gltf; do
      [[ -f $file ]] || continue
      (( $(wc -c < "$file") <= posec_fuzz_seed_max_bytes )) || continue
      cp -- "$file" "$out/posec__$(basename -- "$file")"
    done
    rm -rf -- "$tmp"
  fi

  # The Khronos glTF-Validator's test files (a fault of every kind the specification names), where
  # the corpus is at hand.
  local corpus=${POSEC_GLTF_CORPUS:-$source_dir/../shared/data/gltf-validator}
  if [[ $target == gltf && -d $corpus ]]; then
    while IFS= read -r -d '' file; do
      cp -- "$file" "$out/validator__$(basename -- "$(dirname -- "$file")")__$(basename -- "$file")"
    done < <(find "$corpus" -type f \( -name '*.gltf' -o -name '*.glb' \) -size -65k -print0 | sort -z)
  fi
}
