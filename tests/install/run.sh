#!/usr/bin/env bash
# install.consumer: `cmake --install` into a scratch prefix, then build and run a consumer project
# against it with find_package(posec), and run the installed tool.
set -euo pipefail
build_dir=$1 source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
"$work/prefix/bin/posec" --version
cmake -S "$source_dir/tests/install/consumer" -B "$work/consumer" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/consumer" >/dev/null
out=$("$work/consumer/consumer" "$source_dir/samples/arm/arm.skeleton.json")
echo "$out"
# The arm's elbow hangs 0.3 m below a shoulder 1.4 m up.
[[ "$out" == *"elbow at 0.000000 1.100000 0.000000" ]]
