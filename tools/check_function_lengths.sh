#!/usr/bin/env bash
# check_function_lengths.sh [ROOT] [MAX]: every function in src/ is at most MAX lines (default 150),
# as universal-ctags measures them (its line and end fields). Prints the longest ones, and those over.
set -euo pipefail
root=${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}
max=${2:-150}
cd "$root"
ctags --output-format=json --fields=+ne --kinds-c++=f -R -f - src | python3 -c '
import json, sys
limit = int(sys.argv[1])
rows = sorted((j["end"] - j["line"] + 1, j["path"], j["line"], j["name"])
              for j in map(json.loads, sys.stdin) if "end" in j)
for n, path, line, name in rows[-5:]:
    print(f"{n:5} {path}:{line} {name}")
over = [r for r in rows if r[0] > limit]
for n, path, line, name in over:
    print(f"{path}:{line}: {name} is {n} lines, over {limit}")
sys.exit(1 if over else 0)
' "$max"
