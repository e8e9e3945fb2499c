#!/usr/bin/env bash
# ./test.sh — the same set-up as run.sh, then build and run every test (ctest), non-zero on
# any failure. GUI tests run with QT_QPA_PLATFORM=offscreen.
#   ./test.sh --sanitize   build the core and sim tests with ASan+UBSan into build-asan/, with
#                          assertions on, and run them (CI does both)
set -euo pipefail
cd "$(dirname "$0")"
ROOMBOTS_SOURCED=1 source ./run.sh
install_packages
export QT_QPA_PLATFORM=offscreen
JOBS=${JOBS:-$(nproc)}

if [ "${1:-}" = "--sanitize" ]; then
    dir=build-asan
    # (no NDEBUG, and Qt's assertions forced on: the checks run under the sanitizers)
    build "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g -DQT_FORCE_ASSERTS" \
        -DROOMBOTS_SANITIZE=ON -DROOMBOTS_BUILD_GUI=OFF \
        -DROOMBOTS_BUILD_BENCHMARKS=OFF -- --target roombots_sanitized_tests
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    ctest --test-dir "$dir" -L 'core|sim' --output-on-failure -j "$JOBS"
    exit 0
fi

build "${BUILD_DIR:-build}"
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j "$JOBS"
