#!/usr/bin/env bash
# Checksums of every bundled scenario's recorded data (trajectory*.csv,
# tracking.csv, summary.json without its wall-clock field), one line a file.
#
#   tools/output_checksums.sh            # print them
#   tools/output_checksums.sh --check    # compare with tools/output_checksums.txt
#
# A change that must keep every run bit for bit (a refactor) leaves the list
# unchanged. The runs are deterministic on one machine; a machine with another
# libm may differ in the last bits of the chaotic tracking runs.
set -euo pipefail
cd "$(dirname "$0")/.."

dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cargo run --quiet --release --bin manip -- demo --out "$dir/out" > /dev/null

list() {
  (cd "$dir/out" && find . -name '*.csv' -o -name 'summary.json' | LC_ALL=C sort) |
    while read -r f; do
      case "$f" in
        *summary.json) sum=$(grep -v '"wall_seconds"' "$dir/out/$f" | sha256sum) ;;
        *) sum=$(sha256sum < "$dir/out/$f") ;;
      esac
      echo "${sum%% *}  ${f#./}"
    done
}

if [ "${1:-}" = "--check" ]; then
  if diff <(list) tools/output_checksums.txt; then
    echo "output checksums: all equal"
  else
    echo "output checksums differ (< now, > recorded)" >&2
    exit 1
  fi
else
  list
fi
