#!/usr/bin/env bash
# The simulated camera's two render threads under ThreadSanitizer: builds
# tests/probes/band_helper_race_probe.cpp with the renderer's sources and
# -fsanitize=thread, runs it (free CPUs, then both threads on one CPU, where
# the scheduler interleaves them at any instruction), and fails on a race
# report or a frame that differs from the one thread's.
# Run by make test with CXX set.
set -euo pipefail
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sources=(tests/probes/band_helper_race_probe.cpp tools/sim/camera_render.cpp tools/sim/world.cpp
         app/vision/camera_model.cpp)
if ! "${CXX:-g++}" -std=c++17 -O1 -g -fsanitize=thread -Ihal/include -Iapp -Itools -isystem /usr/include/eigen3 \
        "${sources[@]}" -o "$work/probe" 2>"$work/build.log"; then
    echo "band_helper_races: the probe did not build:"; cat "$work/build.log"; exit 1
fi
run() {
    if ! TSAN_OPTIONS="halt_on_error=1 exitcode=66" "$@" >"$work/out" 2>&1; then
        echo "band_helper_races: $* failed:"; cat "$work/out"; exit 1
    fi
    echo "$*: $(tail -n 1 "$work/out")"
}
run "$work/probe" tools/worlds/scenarios/mover_crossing.world
run "$work/probe" tools/worlds/lab.world
if command -v taskset >/dev/null; then
    run taskset -c 0 "$work/probe" tools/worlds/scenarios/mover_crossing.world
fi
