#!/usr/bin/env bash
# Installs what is missing, builds posec (Release) and compiles the humanoid sample's walk clip.
# Only posec's runtime dependencies are needed: the tests and benchmarks are built by tools/test.sh.
#   POSEC_CMAKE_ARGS   more arguments for the configure step (tools/test.sh hides the test-only
#                      packages from CMake with it, to build as a fresh machine does)
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
# shellcheck disable=SC2086  # the extra arguments are split on spaces, as on a command line
cmake --preset release --no-warn-unused-cli -DPOSEC_BUILD_TESTS=OFF -DPOSEC_BUILD_BENCH=OFF ${POSEC_CMAKE_ARGS:-} >/dev/null
cmake --build --preset release
mkdir -p out
./build/release/posec compile samples/humanoid/humanoid.skeleton.json \
  samples/humanoid/walk.pose.json -o out/humanoid_walk.csv
echo "posec wrote $(pwd)/out/humanoid_walk.csv ($(($(wc -l < out/humanoid_walk.csv) - 1)) rows of world matrices)"
