#!/usr/bin/env bash
# Builds the libFuzzer targets (preset `fuzz`, clang + ASan + UBSan) and runs each for N seconds (default 60)
# on a scratch copy of its seed corpus in tests/fuzz/corpus/<target>/. Findings (crash-*, leak-*, timeout-*)
# land in build-fuzz/findings/<target>/; turn each into a regression test (docs/reliability.md).
# usage: scripts/fuzz.sh [SECONDS] [TARGET...]   (targets: scenario pathcsv profile protocol)
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scenario pathcsv profile protocol)
[ -f build-fuzz/CMakeCache.txt ] || cmake --preset fuzz >/dev/null
build_targets=()
for t in "${targets[@]}"; do build_targets+=("fuzz_$t"); done
cmake --build --preset fuzz -j 2 --target "${build_targets[@]}"
status=0
for t in "${targets[@]}"; do
  bin="build-fuzz/tests/fuzz/fuzz_$t"
  work="build-fuzz/corpus/$t"
  out="build-fuzz/findings/$t"
  mkdir -p "$work" "$out"
  cp -n tests/fuzz/corpus/"$t"/* "$work"/ 2>/dev/null || true
  echo "== fuzz_$t for ${secs}s"
  log="build-fuzz/fuzz_$t.log"
  if ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
      "$bin" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
      -artifact_prefix="$out/" "$work" >"$log" 2>&1; then
    echo "   ok: $(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}') executions," \
         "$(grep -E '^stat::new_units_added' "$log" | awk '{print $2}') new units, corpus $(ls "$work" | wc -l) files"
  else
    status=1
    echo "   FINDING (see $log):"
    grep -E 'ERROR|SUMMARY|fuzz_[a-z]+:|Test unit written' "$log" | head -20 | sed 's/^/   /'
  fi
done
exit $status
