#!/bin/bash
# Installs spbd from BUILD into a scratch prefix, builds tests/embed/consumer against the
# installed package (find_package(spbd)), and runs it on the example hall: the outside
# program must build with nothing but the package, and play its task to completion.
# Usage: package_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 source=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
test -f "$scratch/prefix/include/spbd/session/session.h"
test -f "$scratch/prefix/lib/cmake/spbd/spbdConfig.cmake"
cmake -S "$source/tests/embed/consumer" -B "$scratch/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$scratch/prefix" >"$scratch/configure.log" || { cat "$scratch/configure.log"; exit 1; }
cmake --build "$scratch/consumer" >"$scratch/build.log" || { cat "$scratch/build.log"; exit 1; }
out=$("$scratch/consumer/patrol_once" "$source/examples/worlds/patrol.world")
echo "$out"
grep -q '^completed at ' <<<"$out"
grep -q '^  orientation(' <<<"$out"
