#!/usr/bin/env bash
# The REPL's start, as a person sees it: `spbd repl` on the example hall, reading no
# commands, from exec to exit; the median of 11 runs (wall, and user + sys CPU).
set -euo pipefail
spbd=${1:-build/interpreter/spbd}
runs=$(for i in $(seq 11); do
  /usr/bin/time -f "%e %U %S" "$spbd" repl --quiet </dev/null 2>&1 >/dev/null | tail -1
done)
wall=$(awk '{ print $1 * 1000 }' <<<"$runs" | sort -n | sed -n 6p)
cpu=$(awk '{ print ($2 + $3) * 1000 }' <<<"$runs" | sort -n | sed -n 6p)
echo "spbd repl start: median ${wall} ms wall, ${cpu} ms CPU (11 runs)"
