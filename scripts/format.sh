#!/usr/bin/env bash
# The C++ format check: every .cpp and .h under core/ ui/ app/ tests/ python/ must match the root .clang-format.
#   scripts/format.sh          check (clang-format --dry-run -Werror); exit 1 naming the files that are off
#   scripts/format.sh --fix    format them in place (clang-format -i)
# Installs clang-format (Debian 12: clang-format 14, the version the tree is formatted with) when it is
# missing. Uses sudo when not root.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v clang-format >/dev/null 2>&1; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "format: installing clang-format"
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends clang-format >/dev/null
fi
mapfile -d '' files < <(find core ui app tests python \( -name '*.cpp' -o -name '*.h' \) -print0 | sort -z)
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  echo "format: ${#files[@]} files formatted ($(clang-format --version))"
  exit 0
fi
if out=$(clang-format --dry-run -Werror "${files[@]}" 2>&1); then
  echo "format: ${#files[@]} files match .clang-format"
  exit 0
fi
echo "format: these files do not match .clang-format (scripts/format.sh --fix formats them):"
grep -o '^[^:]*:[0-9]*:[0-9]*: error' <<<"$out" | cut -d: -f1 | sort -u | sed 's/^/  /'
echo "first differences:"
head -n 30 <<<"$out"
exit 1
