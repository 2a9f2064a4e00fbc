#!/usr/bin/env bash
# Builds the fuzz targets with clang (ASan + UBSan + libFuzzer) and fuzzes each one for RUNS
# executions, starting from its committed seed corpus; prints the figures libFuzzer reports.
#
#   bash tests/fuzz/run.sh [TARGET...]      TARGET: scenario policy_json runs_csv (default: all)
#   RUNS=1000000 JOBS=2 BUILD=build-fuzz WORK=build-fuzz/fuzz-work bash tests/fuzz/run.sh
#
# New inputs go to WORK/corpus/TARGET (the committed corpus is only read); a crash, leak,
# timeout or out-of-memory input is written to WORK/artifacts/TARGET/ and fails the script.
# To keep a fixed crasher as a regression input, copy it to tests/fuzz/crashers/TARGET/; the
# test fuzz.replay_TARGET replays it (both in this build and in the normal one).
set -euo pipefail
cd "$(dirname "$0")/../.."
RUNS=${RUNS:-1000000}
JOBS=${JOBS:-2}
BUILD=${BUILD:-build-fuzz}
WORK=${WORK:-$BUILD/fuzz-work}
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scenario policy_json runs_csv)

# Per target: longest input (the shipped policy file, 47 kB, is replayed whole by ctest; the
# fuzzer starts from its truncation and from the small seeds), time limit per input (s), dictionary.
declare -A max_len=([scenario]=8192 [policy_json]=16384 [runs_csv]=8192)
declare -A timeout=([scenario]=10 [policy_json]=10 [runs_csv]=5)
declare -A dict=([scenario]=tests/fuzz/scenario.dict [policy_json]=tests/fuzz/json.dict [runs_csv]=tests/fuzz/runs_csv.dict)

if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  launcher=()
  command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  CC=clang CXX=clang++ cmake -S . -B "$BUILD" -DISIM_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DISIM_WITH_MPI=OFF "${launcher[@]}"
fi
cmake --build "$BUILD" -j"$JOBS" --target "${targets[@]/#/fuzz_}"

# Leaks are checked after each input that allocated more than it freed (libFuzzer's default with
# ASan). No allocation stacks and a smaller quarantine: yaml-cpp and nlohmann_json allocate for
# every node and ASan's bookkeeping otherwise halves the rate; rerun a crasher with
# ASAN_OPTIONS= for the full report.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:malloc_context_size=0:quarantine_size_mb=64}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
for t in "${targets[@]}"; do
  mkdir -p "$WORK/corpus/$t" "$WORK/artifacts/$t"
  log="$WORK/$t.log"
  seeds=(tests/fuzz/corpus/$t)
  [ -d tests/fuzz/crashers/$t ] && seeds+=(tests/fuzz/crashers/$t)
  echo "== fuzz_$t: $RUNS executions (log: $log)"
  start=$(date +%s)
  if "$BUILD/bin/fuzz_$t" -runs="$RUNS" -max_len="${max_len[$t]}" -timeout="${timeout[$t]}" \
      -rss_limit_mb=2048 -malloc_limit_mb=2048 -dict="${dict[$t]}" -print_final_stats=1 \
      -artifact_prefix="$WORK/artifacts/$t/" "$WORK/corpus/$t" "${seeds[@]}" > "$log" 2>&1; then
    result=ok
  else
    result=FAILED
    status=1
  fi
  secs=$(( $(date +%s) - start ))
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  execs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}' || true)
  rate=$(grep -E '^stat::average_exec_per_sec' "$log" | awk '{print $2}' || true)
  echo "   $result: ${execs:-?} executions in ${secs} s (${rate:-?} exec/s); last status: $last"
  ls "$WORK/artifacts/$t" | sed 's/^/   artifact: /' || true
done
exit $status
