#!/usr/bin/env bash
# check_layers.sh: every source file includes only headers of its own layer or the layers below it,
#   base ← model ← formats ← pipeline ← cli
# (src/<layer>/ and include/posec/<layer>/). Prints each include that reaches up, and fails if any.
set -euo pipefail
root=${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}
declare -A rank=([base]=0 [model]=1 [formats]=2 [pipeline]=3 [cli]=4)
bad=0
for layer in "${!rank[@]}"; do
  for dir in "$root/src/$layer" "$root/include/posec/$layer"; do
    [[ -d $dir ]] || continue
    while IFS= read -r hit; do
      file=${hit%%:*}
      rest=${hit#*:}
      line=${rest%%:*}
      target=$(sed -E 's/.*#include "(posec\/)?([a-z_]+)\/.*/\2/' <<<"$rest")
      [[ -n ${rank[$target]+set} ]] || continue
      if (( rank[$target] > rank[$layer] )); then
        echo "${file#"$root"/}:$line: $layer includes $target, a layer above it: ${rest#*:}"
        bad=1
      fi
    done < <(grep -Hn '#include "' -r "$dir" || true)
  done
done
if ((bad)); then exit 1; fi
echo "layers: every include points down (base ← model ← formats ← pipeline ← cli)"
