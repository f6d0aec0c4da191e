#!/usr/bin/env bash
# Builds and runs the .task front-end benchmarks, times luac5.4 -p on Lua of the same size, prints the targets.
# Usage: bench/run.sh [build-dir]   (default: build-bench at the top of the repository)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(realpath -m "${1:-$root/build-bench}")
runs=5

if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPBD_BENCH=ON -DSPBD_WERROR=ON
fi
ninja -C "$build" -j2 spbd_bench_syntax
bench="$build/bench/spbd_bench_syntax"
out="$build/bench"

# spbd: parse, format and tree memory (repetitions and medians are set in the benchmark).
"$bench" --benchmark_out="$out/syntax_bench.json" --benchmark_out_format=json
median() { jq -r --arg n "$1" --arg f "$2" \
  '.benchmarks[] | select(.aggregate_name == "median" and (.run_name | startswith($n + "/"))) | .[$f]' \
  "$out/syntax_bench.json"; }
parse_mbs=$(median BM_Parse bytes_per_second | awk '{ printf "%.1f", $1 / 1e6 }')
format_mbs=$(median BM_Format bytes_per_second | awk '{ printf "%.1f", $1 / 1e6 }')
ratio=$(median BM_Parse tree_bytes_per_text_byte | awk '{ printf "%.2f", $1 }')

# luac5.4 -p on Lua of the same size and shape: median CPU time (user + sys) of $runs runs,
# like the benchmark's CPU time; wall time is shown beside it.
"$bench" --write-lua="$out/tasks.lua"
lua_bytes=$(stat -c %s "$out/tasks.lua")
luac5.4 -p "$out/tasks.lua"  # warm the page cache; fails loudly if the Lua is not valid
cpu=() wall=()
for _ in $(seq "$runs"); do
  read -r w u s < <( { /usr/bin/time -f "%e %U %S" luac5.4 -p "$out/tasks.lua"; } 2>&1 )
  wall+=("$w") cpu+=("$(echo "$u + $s" | bc)")
done
mid() { printf '%s\n' "$@" | sort -g | sed -n "$(( ($# + 1) / 2 ))p"; }
luac_cpu=$(mid "${cpu[@]}") luac_wall=$(mid "${wall[@]}")
luac_mbs=$(echo "$lua_bytes / $luac_cpu / 1000000" | bc -l | awk '{ printf "%.1f", $1 }')

met() { if awk "BEGIN { exit !($1) }"; then echo yes; else echo NO; fi; }
echo
printf '%-26s %10s   %-18s %s\n' "measure" "median" "target" "met"
printf '%-26s %10s   %-18s %s\n' "spbd parse (MB/s)" "$parse_mbs" ">= 100" "$(met "$parse_mbs >= 100")"
printf '%-26s %10s   %-18s %s\n' "spbd format (MB/s)" "$format_mbs" ">= 50" "$(met "$format_mbs >= 50")"
printf '%-26s %10s   %-18s %s\n' "tree memory / text" "$ratio" "<= 10" "$(met "$ratio <= 10")"
printf '%-26s %10s   %-18s %s\n' "luac5.4 -p (MB/s)" "$luac_mbs" "spbd parse >= it" "$(met "$parse_mbs >= $luac_mbs")"
echo "(MB = 10^6 bytes; rates from CPU time; luac5.4 -p median wall time ${luac_wall}s, CPU ${luac_cpu}s for $lua_bytes bytes)"
