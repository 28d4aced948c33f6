#!/usr/bin/env bash
# Peak resident memory of a long run: the 8-link pseudo-inverse planner of
# thesis-pi-corrected for STEPS steps (default 10^7), streamed to a
# temporary folder (about 640 bytes of CSV a step: 6.4 GB for 10^7).
#
#   tools/long_run_memory.sh [STEPS]     (needs GNU time: apt-get install time)
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-10000000}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cargo build --quiet --release --bin manip
sed "s/^steps = 600/steps = $steps/" crates/sim/scenarios/thesis-pi-corrected.toml > "$dir/long.toml"
/usr/bin/time -v target/release/manip run "$dir/long.toml" --out "$dir/out" > /dev/null 2> "$dir/time.txt"
grep -E "Elapsed|Maximum resident" "$dir/time.txt"
ls -l "$dir/out/trajectory.csv" | awk '{print "trajectory.csv bytes:", $5}'
