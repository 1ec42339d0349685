#!/usr/bin/env bash
# Builds and runs every test of dfnkit on a fresh Debian 12 machine (installs what is missing):
# the Release build with internal checks (unit tests, properties, the installed-package test),
# then the libFuzzer build (corpus replays and a short bounded fuzzing run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh

cmake --preset ci
cmake --build --preset ci

cmake --preset fuzz
cmake --build --preset fuzz
ctest --preset fuzz

# Last, so that its summary closes the output.
ctest --preset ci
