#!/usr/bin/env bash
# Runs a Python oracle with the oracles' venv (tests/oracle/.venv, made by tools/test.sh from
# tests/oracle/requirements.txt). Skipped (exit code 77) when the venv, or the module the oracle
# needs, is missing; otherwise the oracle's own exit status (77 too when its data is absent).
#   usage: venv_run.sh SOURCE_DIR MODULE SCRIPT [ARG…]
set -euo pipefail
source_dir=$1
module=$2
script=$3
shift 3
python=$source_dir/tests/oracle/.venv/bin/python
if [ ! -x "$python" ] || ! "$python" -c "import $module" 2>/dev/null; then
  echo "no tests/oracle/.venv with $module (tools/test.sh installs tests/oracle/requirements.txt): $(basename "$script") skipped"
  exit 77
fi
exec "$python" "$source_dir/tests/oracle/$script" "$@"
