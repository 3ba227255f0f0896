#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang, ASan and UBSan (into build-fuzz/
# by default) and runs each for a bounded time on its seed corpus.
#   tests/fuzz/run.sh [SECONDS_PER_HARNESS] [BUILD_DIR]
# Defaults: 25 s per harness (two harnesses: under a minute of fuzzing; the
# first build takes a few minutes more), build-fuzz. Needs Debian's clang and
# libclang-rt-14-dev. Exits non-zero on any finding; the input that caused it
# is saved under BUILD_DIR/findings/ (reproduce: BUILD_DIR/bin/HARNESS FILE).
# Prints one summary line per harness: executions, seconds, findings.
set -uo pipefail
cd "$(dirname "$0")/../.."
SECONDS_PER=${1:-25}
BUILD=${2:-build-fuzz}
CMAKE=/usr/bin/cmake
if ! command -v clang++ >/dev/null; then
  echo "fuzz: clang++ not found (apt-get install clang libclang-rt-14-dev)"
  exit 1
fi
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  CXX=clang++ "$CMAKE" -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCUV_BUILD_FUZZ=ON \
    -DCUV_BUILD_TESTS=OFF -DCUV_BUILD_BINDINGS=OFF >/dev/null || exit 1
fi
"$CMAKE" --build "$BUILD" -j "$(nproc)" --target fuzz_unwrap fuzz_files -- --no-print-directory >"$BUILD/build.log" 2>&1 \
  || { tail -30 "$BUILD/build.log"; exit 1; }

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
mkdir -p "$BUILD/findings"
status=0
for harness in fuzz_unwrap fuzz_files; do
  corpus="$BUILD/corpus/$harness"  # grows from run to run; the seeds stay read-only
  mkdir -p "$corpus"
  seeds=("tests/fuzz/corpus/$harness")
  [ "$harness" = fuzz_files ] && seeds+=(tests/bad_input/meshes)
  log="$BUILD/$harness.log"
  "$BUILD/bin/$harness" -max_total_time="$SECONDS_PER" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$BUILD/findings/$harness-" "$corpus" "${seeds[@]}" >"$log" 2>&1
  rc=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  time=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  findings=$(ls "$BUILD/findings" | grep -c "^$harness-" || true)
  echo "fuzz: $harness: ${runs:-?} executions in ${SECONDS_PER} s (${time:-?}/s), exit $rc, $findings finding(s) so far"
  if [ $rc -ne 0 ]; then
    status=1
    grep -E "FUZZ FINDING|ERROR: |runtime error|SUMMARY" "$log" | head -5
  fi
done
exit $status
