#!/usr/bin/env bash
# setup.sh: install what spbd needs (Debian 12), build it, and run one of its jobs.
#
#   ./setup.sh main   build, then spbd's main job: check and format the examples, play
#                     brave patrolling back in the example hall (build/patrol.png), and
#                     start the studio on it (it prints its address; Ctrl-C ends it)
#   ./setup.sh test   build with warnings as errors and run every test (the studio's
#                     browser tests too: Chromium and playwright-core are installed for
#                     them); then build with AddressSanitizer + UndefinedBehaviorSanitizer
#                     and run them again (less the browser tests)
#   ./setup.sh build  install and build only
#
# Missing Debian packages are installed with apt-get (as root, or through sudo).
# Idempotent: when everything is installed and built, it only runs the job.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(
  cmake ninja-build g++ pkg-config   # the toolchain
  libgtest-dev libgmock-dev          # unit and golden tests
  libbenchmark-dev                   # bench/
  libcli11-dev                       # the spbd command line
  libcpp-httplib-dev                 # spbd studio's HTTP server
  nlohmann-json3-dev                 # recordings, edits as JSON, JSON traces read back
  libopencv-dev libopencv-contrib-dev  # the overhead view, ArUco markers, distance fields
  libpng-dev                         # PNG floorplans and maps read, overhead views written
  libeigen3-dev                      # geometry
  liblua5.4-dev                      # predicate models (stdlib/models/*.lua), embedded
  libompl-dev                        # goto's path planning (OMPL 1.5; brings Boost and Eigen)
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev  # named by OMPL's CMake file
  lua5.4                             # the Lua module's test; bench/ compares the parser with luac5.4 -p
  # ROS 1 (the ROS backend, spbd ros serve, their tests through a real master)
  libroscpp-dev libgeometry-msgs-dev libnav-msgs-dev libsensor-msgs-dev libstd-srvs-dev libtf2-ros-dev
  librosbag-storage-dev librosbag-dev pluginlib-dev ros-core-dev ros-message-generation python3-rosbag
  python3-rostopic python3-rosservice python3-rosparam python3-geometry-msgs python3-nav-msgs python3-sensor-msgs python3-std-srvs
  python3-tf2-ros                    # tests/ros/: the TF tree looked up as RViz does
  iproute2                           # tests/ros/: two network namespaces stand for two machines
)
JOBS=2  # the machines have 2 cores

log() { printf '== %s\n' "$*" >&2; }

install_missing() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { log "missing packages: ${missing[*]}; run as root to install them"; exit 2; }
    sudo=(sudo)
  fi
  log "installing ${missing[*]}"
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

# The browser tests' tools (./setup.sh test): Debian's Chromium, node and npm (unless a
# node is there already), and playwright-core at the version tests/studio/package-lock.json pins.
browser_tools() {
  local wanted=()
  [ -x /usr/bin/chromium ] || wanted+=(chromium)
  command -v node >/dev/null && command -v npm >/dev/null || wanted+=(nodejs npm)
  [ ${#wanted[@]} -eq 0 ] || install_missing "${wanted[@]}"
  if [ ! -d tests/studio/node_modules/playwright-core ]; then
    log "npm ci in tests/studio (playwright-core; it downloads no browser)"
    (cd tests/studio && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error)
  fi
}

# build DIR [cmake options...]
build() {
  local dir=$1; shift
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
  ninja -C "$dir" -j "$JOBS" --quiet
}

main_job() {
  local spbd=build/interpreter/spbd
  log "spbd check examples/*.task"
  "$spbd" check examples/*.task
  log "spbd fmt --check examples/*.task"
  "$spbd" fmt --check examples/*.task
  for f in examples/*.task; do
    log "spbd fmt $f"
    "$spbd" fmt "$f"
  done
  log "the examples are checked and in the canonical layout"
  log "spbd run examples/t04_brave_patrolling.task --world examples/worlds/patrol.world --render build/patrol.png"
  "$spbd" run examples/t04_brave_patrolling.task --world examples/worlds/patrol.world --render build/patrol.png
  log "brave patrolling played back; the hall and the robot's path are drawn in build/patrol.png"
  # The studio edits a copy, so that touching the page leaves examples/ as it is.
  mkdir -p build/studio
  [ -e build/studio/brave_patrolling.task ] || cp examples/t04_brave_patrolling.task build/studio/brave_patrolling.task
  log "spbd studio build/studio/brave_patrolling.task --world examples/worlds/patrol.world (Ctrl-C ends it)"
  exec "$spbd" studio build/studio/brave_patrolling.task --world examples/worlds/patrol.world
}

test_job() {
  log "tests (warnings as errors)"
  ctest --test-dir build -j "$JOBS" --output-on-failure --timeout 120
  log "build with AddressSanitizer + UndefinedBehaviorSanitizer"
  build build-asan -DSPBD_WERROR=ON -DSPBD_SANITIZE=ON -DSPBD_BENCH=OFF
  log "tests under the sanitizers"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan -j "$JOBS" --output-on-failure --timeout 300
}

job=${1:-main}
case "$job" in
  main|test|build) ;;
  *) echo "usage: ./setup.sh main|test|build" >&2; exit 2 ;;
esac
install_missing "${PACKAGES[@]}"
if [ "$job" = test ]; then browser_tools; fi
log "build"
build build -DSPBD_WERROR=ON
case "$job" in
  main) main_job ;;
  test) test_job ;;
esac
