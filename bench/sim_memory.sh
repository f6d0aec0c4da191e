#!/usr/bin/env bash
# Peak memory of the whole `spbd sim` program on Stage's cave (simple.world: the cave
# bitmap and its two Pioneers with laser and 16 sonars), as /usr/bin/time -v reports it
# (max RSS, in MB = 10^6 bytes). Target (issue 3): at most 50 MB.
#   bench/sim_memory.sh [build-dir]      (default: build)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
spbd=$build/interpreter/spbd
world=$here/../shared/stage-worlds/simple.world
[ -x "$spbd" ] || { echo "no $spbd: build first" >&2; exit 2; }
[ -f "$world" ] || { echo "no $world" >&2; exit 2; }
command -v /usr/bin/time >/dev/null || { echo "needs /usr/bin/time (Debian package time)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
measure() {  # label, then spbd's arguments
  local label=$1
  shift
  /usr/bin/time -v "$spbd" sim "$world" "$@" >/dev/null 2>"$out/time.txt"
  local kb
  kb=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$out/time.txt")
  printf '%-44s max RSS %6.1f MB\n' "$label" "$(awk -v kb="$kb" 'BEGIN { print kb * 1024 / 1e6 }')"
}
measure "spbd sim simple.world --duration 60" --duration 60
measure "spbd sim simple.world --duration 60 --render" --duration 60 --render "$out/cave.png"
