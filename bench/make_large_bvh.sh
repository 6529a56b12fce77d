#!/usr/bin/env bash
# make_large_bvh.sh [SRC [OUT [MIN_MB]]]: a large real BVH made by repeating SRC's motion lines until
# OUT is at least MIN_MB MiB (default 100; 1 MiB = 1048576 bytes, so also ≥ MIN_MB × 10^6 bytes).
#
# The header (HIERARCHY … "Frame Time:") is copied byte for byte except the number on the "Frames:"
# line, which becomes the real count. Motion lines are written with one line ending throughout: the
# one most of SRC's motion lines use (CRLF or LF; SRC may mix them, as cmu_12_01_walk.bvh does);
# blank motion lines are dropped. The repeated clip jumps back to frame 0 at each repetition, which
# a reader does not care about.
#
# SRC defaults to ${POSEC_TEST_DATA:-<repo>/../shared/data/bvh}/cmu_12_01_walk.bvh; OUT to
# large.bvh in the current directory.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
data=${POSEC_TEST_DATA:-$here/../../shared/data/bvh}
src=${1:-$data/cmu_12_01_walk.bvh}
out=${2:-large.bvh}
min_mb=${3:-100}

die() { echo "make_large_bvh.sh: $*" >&2; exit 2; }
[[ -r $src ]] || die "cannot read $src (set POSEC_TEST_DATA or pass SRC)"
[[ $min_mb =~ ^[0-9]+$ ]] || die "MIN_MB must be a whole number, got '$min_mb'"

# Line numbers of "Frames:" and "Frame Time:" (the header's last line).
frames_line=$(grep -n -m1 -a -E '^[[:space:]]*Frames:' "$src" | cut -d: -f1 || true)
time_line=$(grep -n -m1 -a -E '^[[:space:]]*Frame[[:space:]]+Time:' "$src" | cut -d: -f1 || true)
[[ -n $frames_line && -n $time_line && $time_line -gt $frames_line ]] ||
  die "$src: no 'Frames:' line followed by a 'Frame Time:' line"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/make_large_bvh.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

# One copy of the motion, normalised: CR stripped, blank lines dropped, the majority ending added.
tail -n +"$((time_line + 1))" "$src" | awk '
  { if (sub(/\r$/, "")) crlf++; else lf++ }
  /^[ \t]*$/ { next }
  { line[++n] = $0 }
  END {
    eol = (crlf >= lf) ? "\r\n" : "\n"
    for (i = 1; i <= n; i++) printf "%s%s", line[i], eol
    print n > "/dev/stderr"
  }' >"$tmp/block" 2>"$tmp/count"
block_frames=$(cat "$tmp/count")
block_bytes=$(stat -c %s "$tmp/block")
[[ $block_frames -gt 0 ]] || die "$src: no motion lines"

head -n "$time_line" "$src" >"$tmp/header"
header_bytes=$(stat -c %s "$tmp/header")
min_bytes=$((min_mb * 1048576))
repeats=$(((min_bytes - header_bytes + block_bytes - 1) / block_bytes))
((repeats >= 1)) || repeats=1
frames=$((repeats * block_frames))

# The header with the real frame count; the rest of the Frames: line (e.g. its CR) stays as it was.
sed -E "${frames_line}s/^([[:space:]]*Frames:[[:space:]]*)[0-9]+/\\1${frames}/" "$tmp/header" >"$out"
# Doubling: 2^k copies by concatenating the block with itself, then the binary digits of repeats.
cp "$tmp/block" "$tmp/pow"
n=$repeats
while ((n > 0)); do
  if ((n & 1)); then cat "$tmp/pow" >>"$out"; fi
  n=$((n >> 1))
  if ((n > 0)); then cat "$tmp/pow" "$tmp/pow" >"$tmp/pow2" && mv "$tmp/pow2" "$tmp/pow"; fi
done
echo "$out: $(stat -c %s "$out") bytes, $frames frames ($repeats × $block_frames of $(basename "$src"))"
