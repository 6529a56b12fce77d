#!/usr/bin/env bash
# usage: gltf_validator_corpus.sh POSEC SOURCE_DIR
# Runs gltf_validator_corpus.py over ${POSEC_GLTF_CORPUS:-SOURCE_DIR/../shared/data/gltf-validator},
# and samples/gltf, with the three.js comparison when node and tests/oracle/node_modules/three are
# there. Exit 77
# (skipped) without the corpus or python3.
set -euo pipefail
posec=$1
src=$2
corpus=${POSEC_GLTF_CORPUS:-$src/../shared/data/gltf-validator}
if [[ ! -d $corpus ]]; then
  echo "no glTF-Validator corpus at $corpus (set POSEC_GLTF_CORPUS): skipped"
  exit 77
fi
if ! command -v python3 >/dev/null; then
  echo "python3 is missing: skipped"
  exit 77
fi
three=()
if command -v node >/dev/null && [[ -d $src/tests/oracle/node_modules/three ]]; then
  three=(--three "$src/tests/oracle")
else
  echo "node or tests/oracle/node_modules/three missing: positions not compared with three.js"
fi
exec python3 "$src/tests/oracle/gltf_validator_corpus.py" "$posec" "$corpus" --extra "$src/samples/gltf" "${three[@]}"
