#!/usr/bin/env bash
# Installs dependencies, builds, and starts HPPM Studio on the built-in Case 1 (or the scenario given).
# Without a display it plans the scenario headless and writes a screenshot instead.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
scenario="${1:-case1}"
if [ -x build/app/hppm-studio ] && { [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; }; then
  exec build/app/hppm-studio "$scenario"
fi
echo "No display found: planning '$scenario' headless instead of opening the window."
build/app/hppm plan "$scenario" --out "$scenario-path.csv" --report "$scenario-report.json" || true
if [ -x build/app/hppm-studio ]; then
  QT_QPA_PLATFORM=offscreen build/app/hppm-studio --screenshot "$scenario-studio.png" "$scenario"
  echo "Wrote $scenario-studio.png (the studio window after the first plan), $scenario-path.csv and $scenario-report.json."
else
  echo "Wrote $scenario-path.csv and $scenario-report.json."
fi
