#!/usr/bin/env bash
# oracle.pinocchio: runs pinocchio_jacobian.py with the oracles' venv (tests/oracle/.venv, made by
# tools/test.sh from tests/oracle/requirements.txt). Skipped (exit code 77) when the venv or its
# pinocchio is missing.
#   usage: pinocchio_check.sh POSEC SOURCE_DIR
set -euo pipefail
posec=$1
source_dir=$2
python=$source_dir/tests/oracle/.venv/bin/python
if [ ! -x "$python" ] || ! "$python" -c 'import pinocchio' 2>/dev/null; then
  echo "no tests/oracle/.venv with pinocchio (tools/test.sh installs tests/oracle/requirements.txt): oracle.pinocchio skipped"
  exit 77
fi
exec "$python" "$source_dir/tests/oracle/pinocchio_jacobian.py" "$posec"
