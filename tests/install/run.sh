#!/usr/bin/env bash
# install.consumer: `cmake --install` into a scratch prefix; a C++ consumer builds against the
# library with find_package(posec); the installed tool runs; and a project using posec_bake() bakes
# assets, then re-bakes exactly the one whose pose file was touched (depfiles at work).
set -euo pipefail
build_dir=$1 source_dir=$2
compiler=${3:-c++} cxx_flags=${4:-} linker_flags=${5:-}
consumer_flags=(-DCMAKE_CXX_COMPILER="$compiler" -DCMAKE_CXX_FLAGS="$cxx_flags" -DCMAKE_EXE_LINKER_FLAGS="$linker_flags")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
"$work/prefix/bin/posec" --version
test -f "$work/prefix/share/bash-completion/completions/posec"

cmake -S "$source_dir/tests/install/consumer" -B "$work/consumer" -G Ninja "${consumer_flags[@]}" \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/consumer" >/dev/null
out=$("$work/consumer/consumer" "$source_dir/samples/arm/arm.skeleton.json")
echo "$out"
# The arm's elbow hangs 0.3 m below a shoulder 1.4 m up.
[[ "$out" == *"elbow at 0.000000 1.100000 0.000000" ]]

# posec_bake: assets from copies of the samples, so that touching them leaves the tree alone.
assets=$work/assets
mkdir -p "$assets"
cp "$source_dir/samples/arm/arm.skeleton.json" "$source_dir/samples/arm/wave.pose.csv" "$assets/"
cp "$source_dir/samples/arm/wave.pose.json" "$assets/reach.pose.json"
cp "$source_dir/samples/bvh/odd_forms.bvh" "$assets/"
cmake -S "$source_dir/tests/install/bake" -B "$work/bake" -G Ninja "${consumer_flags[@]}" \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DASSET_DIR="$assets" >/dev/null
baked() { cmake --build "$work/bake" | sed -n 's/.*posec: baking \(.*\)$/\1/p' | sort | tr '\n' ' '; }
first=$(baked)
echo "first build baked: $first"
[[ "$first" == "odd_forms.bvh reach.pose.json wave.pose.csv " ]]
again=$(baked)
echo "second build baked: ${again:-nothing}"
[[ -z "$again" ]]
touch -d '+2 seconds' "$assets/wave.pose.csv"
touched=$(baked)
echo "after touching wave.pose.csv: $touched"
[[ "$touched" == "wave.pose.csv " ]]
touch -d '+4 seconds' "$assets/arm.skeleton.json"
skeleton=$(baked)
echo "after touching arm.skeleton.json: $skeleton"
[[ "$skeleton" == "reach.pose.json wave.pose.csv " ]]
grep -q "arm.skeleton.json" "$work/bake/assets/wave.pose.glb.d"
echo "posec_bake re-baked exactly what changed"
