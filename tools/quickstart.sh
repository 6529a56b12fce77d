#!/usr/bin/env bash
# Installs what is missing, builds posec (Release) and compiles the humanoid sample's walk clip.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
mkdir -p out
./build/release/posec compile samples/humanoid/humanoid.skeleton.json \
  samples/humanoid/walk.pose.json -o out/humanoid_walk.csv
echo "posec wrote $(pwd)/out/humanoid_walk.csv ($(($(wc -l < out/humanoid_walk.csv) - 1)) rows of world matrices)"
