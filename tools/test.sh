#!/usr/bin/env bash
# Installs what is missing, builds posec and its tests (Release), installs the pinned test oracles
# from the npm registry, and runs the whole test suite through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh --tests
(cd tests/oracle && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
cmake --preset release >/dev/null
cmake --build --preset release
ctest --preset release --output-on-failure
