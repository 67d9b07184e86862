#!/usr/bin/env bash
# Sets up and builds betty (scripts/setup.sh), runs every test with CTest, then the fuzz targets
# for a fixed number of runs from a fixed seed (tests/fuzz/run.sh --smoke: clang, ASan, UBSan).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
ctest --test-dir build --output-on-failure -j2
tests/fuzz/run.sh --smoke
