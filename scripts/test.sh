#!/usr/bin/env bash
# Sets up and builds betty (scripts/setup.sh), then runs every test with CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
ctest --test-dir build --output-on-failure -j2
