#!/usr/bin/env bash
# Configures (once) and builds the default preset into build/ with warnings as errors.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh
[ -f build/CMakeCache.txt ] || cmake --preset default
cmake --build --preset default -j "$(nproc)"
