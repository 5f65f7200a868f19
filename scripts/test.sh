#!/usr/bin/env bash
# The test command: installs dependencies, builds (warnings as errors) and runs the whole suite headless.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
export QT_QPA_PLATFORM=offscreen
ctest --preset default "$@"
