#!/usr/bin/env bash
# bytes.samples / bytes.real: posec's outputs must be byte for byte those of the committed manifest
# (made by outputs.sh with the posec of 3914ecd, before the pipeline's refactor).
#
# usage: bash check.sh POSEC DATA_DIR MANIFEST --only samples|real
#
# Regenerates the manifest with POSEC (outputs.sh) into a temporary file and compares it with
# MANIFEST (all but its header): exit 0 when identical; 1 when not, after printing the case ids that
# differ and the `diff -u`. The header `# simd: TARGET...` lists the FK SIMD targets (what
# `posec --version` names) the bytes were seen on; on a target not listed, different bytes exit 77
# (skipped), since the batched FK path may round differently on another instruction set. --only
# real also skips when the data folder is absent.
# DATA_DIR is the real BVH folder; $POSEC_TEST_DATA, when set, replaces it (as in the CLI tests).
#
# POSEC_BYTES_UPDATE=1 rewrites MANIFEST with POSEC's outputs instead (for an intended change of
# output bytes: commit the new manifest with the change that explains it), and exits 0.
set -euo pipefail
export LC_ALL=C

usage() {
  echo "usage: bash check.sh POSEC DATA_DIR MANIFEST --only samples|real" >&2
  exit 2
}
[ $# -eq 5 ] && [ "$4" = --only ] || usage
posec=$1
data=${POSEC_TEST_DATA:-$2}
manifest=$3
only=$5
case $only in samples | real) ;; *) usage ;; esac
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

if [ $only = real ] && [ ! -d "$data" ]; then
  echo "no real BVH folder $data (set POSEC_TEST_DATA): bytes.real skipped"
  exit 77
fi

# The manifest's header names the SIMD targets its bytes were seen on. On another target the
# outputs are still compared: identical bytes pass, different ones skip (not fail), since the
# batched FK path may round differently there.
have=$(bash "$here/outputs.sh" --print-simd "$posec")
have=${have#\# simd: }
known_target=1
if [ "${POSEC_BYTES_UPDATE:-0}" != 1 ]; then
  [ -f "$manifest" ] || { echo "check.sh: no manifest $manifest (POSEC_BYTES_UPDATE=1 makes it)" >&2; exit 2; }
  want=$(head -1 "$manifest")
  case " ${want#\# simd: } " in *" $have "*) ;; *) known_target=0 ;; esac
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/posec-bytes-check.XXXXXX")
trap 'rm -rf "$work"' EXIT
bash "$here/outputs.sh" "$posec" "$data" "$work/manifest" --only "$only"

if [ "${POSEC_BYTES_UPDATE:-0}" = 1 ]; then
  cp "$work/manifest" "$manifest"
  echo "POSEC_BYTES_UPDATE=1: $manifest rewritten ($(grep -vc '^#' "$manifest") files)"
  exit 0
fi

if cmp -s <(tail -n +2 "$manifest") <(tail -n +2 "$work/manifest"); then
  echo "bytes.$only: $(grep -vc '^#' "$manifest") files as in $(basename "$manifest") (SIMD target $have)"
  exit 0
fi
if [ $known_target = 0 ]; then
  echo "bytes.$only: outputs differ from $(basename "$manifest"), made on \"$(head -1 "$manifest")\";"
  echo "this machine's FK target is $have, where the batched FK path may round differently: skipped"
  exit 77
fi
# The case ids (a file's path without its last part) whose lines differ, were added or are gone.
echo "bytes.$only: outputs differ from $(basename "$manifest") in these cases:"
diff <(grep -v '^#' "$manifest") <(grep -v '^#' "$work/manifest") | sed -n 's/^[<>] [0-9a-f]*  //p' |
  sed 's|/[^/]*$||' | sort -u | sed 's/^/  /'
echo
diff -u --label "$manifest" --label "posec $posec" "$manifest" "$work/manifest" || true
echo
echo "If the change is intended, POSEC_BYTES_UPDATE=1 rewrites the manifest (see tests/bytes/check.sh)."
exit 1
