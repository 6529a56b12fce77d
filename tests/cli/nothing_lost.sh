#!/usr/bin/env bash
# cli.nothing_lost: a failed or interrupted run leaves an existing output as it was and no
# temporary file behind: SIGINT in the middle of a write, a full disk (/dev/full), a file-size limit
# reached mid-write, and an output that is also an input.
set -u
posec=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
failures=0
passed=0
check() { # NAME CONDITION...
  local name=$1; shift
  if "$@"; then echo "ok    $name"; passed=$((passed + 1)); else echo "FAIL  $name"; failures=$((failures + 1)); fi
}
no_temporaries() { [ -z "$(find . -name '.*.posec-*' -print -quit)" ]; }

# A clip big enough that writing it takes a while: 400,000 frames of a two-joint skeleton.
{
  printf 'HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n'
  printf ' JOINT Spine\n {\n  OFFSET 0 10 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 5 0\n  }\n }\n}\n'
  printf 'MOTION\nFrames: 400000\nFrame Time: 0.01\n'
  awk 'BEGIN { for (i = 0; i < 400000; i++) printf "%d.5 90.25 %d.125 1.5 2.5 3.5 4.5 5.5 6.5\n", i % 97, i % 89 }'
} > big.bvh

# SIGINT while the output is being written.
echo precious > out.csv
"$posec" convert big.bvh -o out.csv -j 1 &
pid=$!
seen=0
for _ in $(seq 1 5000); do
  if [ -n "$(find . -name '.out.csv.posec-*' -print -quit)" ]; then seen=1; break; fi
  sleep 0.001
done
kill -INT $pid 2>/dev/null
wait $pid
status=$?
if [ $seen -eq 1 ]; then
  check "SIGINT mid-write ends the run by the signal (status $status)" [ $status -eq 130 ]
  check "SIGINT leaves the old output untouched" [ "$(cat out.csv)" = precious ]
  check "SIGINT leaves no temporary file" no_temporaries
else
  echo "FAIL  the write finished before SIGINT could be sent; make big.bvh bigger"
  failures=$((failures + 1))
fi

# A full disk.
"$posec" convert big.bvh -o /dev/full --to csv 2> err.txt
status=$?
check "/dev/full is an error (status $status)" [ $status -eq 2 ]
check "/dev/full names the device and the cause" grep -q "posec: error: /dev/full: write failed: No space left on device" err.txt
check "/dev/full is still a device" [ -c /dev/full ]

# A file-size limit reached mid-write (a full disk for a regular file).
( trap '' XFSZ; ulimit -f 64; "$posec" convert big.bvh -o out.csv ) 2> err.txt
status=$?
check "a write that fails mid-way is an error (status $status)" [ $status -eq 2 ]
check "it names the output and the cause" grep -q "posec: error: out.csv: write failed: File too large" err.txt
check "the old output is untouched" [ "$(cat out.csv)" = precious ]
check "no temporary file is left" no_temporaries

# An output that is also an input.
cp big.bvh same.bvh
"$posec" convert same.bvh -o same.bvh 2> err.txt
status=$?
check "writing over an input is refused (status $status)" [ $status -eq 2 ]
check "the input is untouched" cmp -s big.bvh same.bvh
ln -s same.bvh link.bvh
"$posec" convert same.bvh -o link.bvh 2> err.txt
check "also through a symbolic link" grep -q "would overwrite an input" err.txt

echo "$passed passed, $failures failed"
[ $failures -eq 0 ]
