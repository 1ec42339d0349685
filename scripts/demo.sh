#!/usr/bin/env bash
# The main job, for now a DEMO of the exact kernel (the mesher is not written yet): reads the
# thesis' Appendix A example, classifies the box's nodes and ribs against both fractures
# exactly, and writes out/appendix_a_demo.vtu (open it in ParaView).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target kernel_demo
mkdir -p out
./build/release/examples/kernel_demo examples/appendix_a.json -o out/appendix_a_demo.vtu
