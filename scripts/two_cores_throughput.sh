#!/bin/bash
# Issue 22, item 4: does a second realization on the second core slow the first? Each round runs
# one `runner bench` alone, then two identical ones at once; prints seconds per turnover time.
# Usage: scripts/two_cores_throughput.sh [ROUNDS] CONFIG... (e.g. 8 12:768 12:1536). Run it on an
# otherwise idle machine.
set -euo pipefail
runner=${RUNNER:-target/release/runner}
rounds=$1; shift
tmp=$(mktemp -d)
rate() { python3 -c 'import json,sys; print(json.loads(open(sys.argv[1]).readline())["seconds_per_turnover"])' "$1"; }
for config in "$@"; do
  for round in $(seq "$rounds"); do
    "$runner" bench --config "$config" --duration 20 --json > "$tmp/alone.json"
    "$runner" bench --config "$config" --duration 20 --json > "$tmp/first.json" &
    "$runner" bench --config "$config" --duration 20 --json > "$tmp/second.json" &
    wait
    echo "$config round $round alone $(rate "$tmp/alone.json") pair $(rate "$tmp/first.json") $(rate "$tmp/second.json")"
  done
done
