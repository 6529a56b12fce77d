#!/usr/bin/env bash
# Installs what posec's build and tests need on Debian 12, and only what is missing.
# Usage: tools/install-deps.sh [--tests]   (as root, or through sudo)
set -euo pipefail

packages=(cmake ninja-build g++ pkg-config libglm-dev nlohmann-json3-dev libcli11-dev
          libtinygltf-dev libfast-float-dev libhwy-dev libeigen3-dev libcairo2-dev fonts-dejavu-core libmeshoptimizer-dev)
if [[ "${1:-}" == "--tests" ]]; then
  # clang and its runtime for the sanitizer build and libFuzzer; script(1) for the terminal test.
  packages+=(libgtest-dev libbenchmark-dev clang libclang-rt-dev bsdutils universal-ctags)
  # The test oracles (ajv, three.js, glTF-Validator) run in Node; a Node from elsewhere will do.
  command -v node >/dev/null && command -v npm >/dev/null || packages+=(nodejs npm)
  # The Python oracles (Pinocchio) run in a venv; a Python 3 from elsewhere will do.
  command -v python3 >/dev/null && python3 -c 'import venv, ensurepip' 2>/dev/null || packages+=(python3 python3-venv)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

sudo=()
[[ $(id -u) -eq 0 ]] || sudo=(sudo)
echo "installing: ${missing[*]}" >&2
"${sudo[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
