#!/usr/bin/env bash
# ./run.sh — set up this machine (Debian 12), build Release into build/, run the main job:
# the studio on configs/quadruped.xml when a display is available, otherwise the headless
# optimization of the same config. Safe to re-run.
#   ./run.sh --setup-only   install packages and build, run nothing
#   ./run.sh -- ARGS...     pass ARGS to the main job instead of the defaults
set -euo pipefail
cd "$(dirname "$0")"
ROOT=$(pwd)
BUILD_DIR=${BUILD_DIR:-build}

# install what packages.txt lists and this machine lacks
install_packages() {
    local wanted missing=()
    wanted=$(grep -vE '^\s*(#|$)' "$ROOT/packages.txt")
    for p in $wanted; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
    done
    if [ ${#missing[@]} -gt 0 ]; then
        echo "run.sh: installing ${missing[*]}"
        local sudo=""
        [ "$(id -u)" -ne 0 ] && sudo=sudo
        $sudo apt-get update -qq
        DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
    fi
}

# configure (once) and build the given targets (all by default); ROOMBOTS_CMAKE_ARGS adds
# options to the configuration (CI: -DROOMBOTS_WERROR=ON)
build() {
    local dir=$1; shift
    local cmake_args=()
    read -r -a extra <<< "${ROOMBOTS_CMAKE_ARGS:-}"
    cmake_args+=("${extra[@]}")
    while [ $# -gt 0 ] && [ "$1" != "--" ]; do cmake_args+=("$1"); shift; done
    [ "${1:-}" = "--" ] && shift
    export CCACHE_BASEDIR="$ROOT" CCACHE_NOHASHDIR=1
    cmake -S "$ROOT" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "${cmake_args[@]}" >/dev/null
    cmake --build "$dir" "$@"
}

if [ "${ROOMBOTS_SOURCED:-0}" = 1 ]; then return 0; fi

install_packages
build "$BUILD_DIR"
[ "${1:-}" = "--setup-only" ] && exit 0
[ "${1:-}" = "--" ] && shift

CONFIG=configs/quadruped.xml
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
    if [ $# -gt 0 ]; then exec "$BUILD_DIR/app/roombots-studio" "$@"; fi
    exec "$BUILD_DIR/app/roombots-studio" "$CONFIG"
fi
if [ $# -gt 0 ]; then exec "$BUILD_DIR/app/roombots" "$@"; fi
exec "$BUILD_DIR/app/roombots" optimize "$CONFIG"
