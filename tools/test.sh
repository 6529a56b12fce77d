#!/usr/bin/env bash
# Installs what is missing, builds posec and its tests, installs the pinned test oracles from the
# npm registry and PyPI, and runs the whole test suite through ctest: once in Release, once built with
# AddressSanitizer and UndefinedBehaviorSanitizer, then every libFuzzer target for a bounded time.
# First of all it runs the quickstart as a fresh machine would, with the test-only packages hidden
# from CMake, so that the README's first command is proven to need only what it installs.
#   POSEC_FUZZ_SECONDS   seconds per fuzz target (default 45; 0 skips fuzzing)
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh --tests
POSEC_CMAKE_ARGS="-DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON" \
  bash tools/quickstart.sh
(cd tests/oracle && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
# The Python oracles, pinned, in a venv of their own; without it (no network, say) they skip.
if [ ! -x tests/oracle/.venv/bin/python ] || ! cmp -s tests/oracle/requirements.txt tests/oracle/.venv/requirements.txt; then
  rm -rf tests/oracle/.venv
  if python3 -m venv tests/oracle/.venv &&
    tests/oracle/.venv/bin/pip install -q --disable-pip-version-check -r tests/oracle/requirements.txt; then
    cp tests/oracle/requirements.txt tests/oracle/.venv/requirements.txt
  else
    echo "test.sh: the Python oracles could not be installed (tests/oracle/requirements.txt); they will skip" >&2
  fi
fi

# The same tree as the quickstart's, now with the tests and benchmarks: the library is not rebuilt.
cmake --preset release-tests -DCMAKE_DISABLE_FIND_PACKAGE_GTest=OFF -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=OFF >/dev/null
cmake --build --preset release-tests
# Tests run side by side, one per core: each works in a directory of its own.
jobs=$(nproc 2>/dev/null || echo 1)
ctest --preset release-tests --output-on-failure -j "$jobs"

# The same tests under the sanitizers; the glTF oracle spends its time in Node and in the validator,
# and the byte manifests in hashing outputs the tests above have already compared, so both are left
# out here.
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize
ctest --preset sanitize --output-on-failure -E 'oracle.gltf|^bytes[.]' -j "$jobs"

seconds=${POSEC_FUZZ_SECONDS:-45}
if [[ $seconds -gt 0 ]]; then
  POSEC_FUZZ_NO_BUILD=1 bash tools/fuzz.sh "$seconds"
fi
