#!/usr/bin/env bash
# The studio's journey test (tests/journey/tst_journey.cpp) on a real X server: for each screen size, a fresh
# Xvfb, the openbox window manager (it maximizes the window as a desktop would) and the test on Qt's xcb
# platform, driven by xdotool. A fresh config dir per run: no remembered window state or recent files.
# usage: scripts/journey.sh [WxH ...]   (default: 1366x768 1920x1080)
#   JOURNEY_BIN=path (default build/tests/tst_journey), JOURNEY_SHOTS=DIR (a screenshot after each step;
#   needs ImageMagick's import).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${JOURNEY_BIN:-build/tests/tst_journey}
[ -x "$bin" ] || { echo "journey: $bin not built (cmake --build build --target tst_journey)" >&2; exit 2; }
for tool in Xvfb openbox xdotool; do
  command -v "$tool" >/dev/null || { echo "journey: $tool missing (scripts/deps.sh installs it)" >&2; exit 2; }
done
[ $# -gt 0 ] || set -- 1366x768 1920x1080
pids=()
tmp=$(mktemp -d)
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT
for size in "$@"; do
  n=90
  while [ -e "/tmp/.X$n-lock" ] || [ -e "/tmp/.X11-unix/X$n" ]; do n=$((n + 1)); done
  Xvfb ":$n" -screen 0 "${size}x24" -nolisten tcp >"$tmp/xvfb.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X$n" ] && break; sleep 0.1; done
  DISPLAY=":$n" openbox >"$tmp/wm.log" 2>&1 &
  pids+=($!)
  sleep 0.5
  echo "== journey at $size (DISPLAY :$n)"
  mkdir -p "$tmp/config-$size"
  shots=${JOURNEY_SHOTS:+$JOURNEY_SHOTS/$size}
  [ -z "$shots" ] || mkdir -p "$shots"
  DISPLAY=":$n" QT_QPA_PLATFORM=xcb XDG_CONFIG_HOME="$tmp/config-$size" JOURNEY_SHOTS="$shots" "$bin"
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  pids=()
done
