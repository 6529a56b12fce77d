#!/bin/sh
# Regenerates the expected CSV files in this folder with the closed-form oracle
# (tests/oracle/closed_form_fk.py) and checks that each clip's CSV pose file
# gives exactly the same output as its JSON pose file.
# Run from anywhere: sh tests/expected/regenerate.sh
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
oracle="python3 tests/oracle/closed_form_fk.py"
out=tests/expected
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

$oracle --self-test

gen() { # NAME SKELETON [POSE] [--positions]
    name=$1; shift
    $oracle "$@" > "$out/$name"
    echo "wrote $out/$name ($(($(wc -l < "$out/$name") - 1)) rows)"
}
same() { # EXPECTED SKELETON POSE.csv [--positions]
    expected=$1; shift
    $oracle "$@" > "$tmp/check.csv"
    cmp -s "$out/$expected" "$tmp/check.csv" || { echo "MISMATCH: $* differs from $expected" >&2; exit 1; }
    echo "same:  $2 gives $expected"
}

gen arm_wave.world.csv            samples/arm/arm.skeleton.json samples/arm/wave.pose.json
gen arm_rest.world.csv            samples/arm/arm.skeleton.json
gen humanoid_walk.world.csv       samples/humanoid/humanoid.skeleton.json samples/humanoid/walk.pose.json
gen humanoid_walk.positions.csv   samples/humanoid/humanoid.skeleton.json samples/humanoid/walk.pose.json --positions
gen showcase_sweep.world.csv      samples/showcase/showcase.skeleton.json samples/showcase/sweep.pose.json
gen showcase_rest.world.csv       samples/showcase/showcase.skeleton.json

same arm_wave.world.csv           samples/arm/arm.skeleton.json samples/arm/wave.pose.csv
same humanoid_walk.world.csv      samples/humanoid/humanoid.skeleton.json samples/humanoid/walk.pose.csv
same humanoid_walk.positions.csv  samples/humanoid/humanoid.skeleton.json samples/humanoid/walk.pose.csv --positions
same showcase_sweep.world.csv     samples/showcase/showcase.skeleton.json samples/showcase/sweep.pose.csv
