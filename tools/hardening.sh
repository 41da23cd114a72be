#!/usr/bin/env bash
# The hardening stage of the test command (issue 19 "Keep it so"; docs/hardening.md):
#   1. a sanitizer build (AddressSanitizer + UndefinedBehaviorSanitizer, every report fatal) of
#      the library and the loader/model/sensor tests, in its own build directory build-asan/,
#      and those tests run under it;
#   2. the libFuzzer target fuzz_scenario_loader (same build, Clang only) run for a bounded time
#      from the seed corpus fuzz/corpus/ with the dictionary fuzz/scenario.dict.
# Clang with libFuzzer (Debian clang + libclang-rt-14-dev) builds both; without libFuzzer the
# sanitizer build uses whichever compiler there is and the fuzz run is skipped with a message.
#
# Environment:
#   KOSMODYN_HARDENING=0        skip the whole stage
#   KOSMODYN_FUZZ_SECONDS=N     fuzzing time (default 90 s; 0: build the fuzzer, do not run it)
#   KOSMODYN_ASAN_BUILD=DIR     build directory (default build-asan)
#   KOSMODYN_JOBS=N             parallel build jobs (default nproc)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
if [ "${KOSMODYN_HARDENING:-1}" = "0" ]; then
  echo "kosmodyn hardening: skipped (KOSMODYN_HARDENING=0)"
  exit 0
fi
build="${KOSMODYN_ASAN_BUILD:-build-asan}"
jobs="${KOSMODYN_JOBS:-$(nproc)}"
fuzz_seconds="${KOSMODYN_FUZZ_SECONDS:-90}"
# The loader's, the models' and the sensors' tests, and the rigid-body tests with their
# no-allocation checks (tests/common/allocation_counter.hpp counts through ASan's allocator hooks
# in this build, since ASan owns malloc). The other executables are left to the normal build to
# keep this stage inside CI's time.
tests=(test_scenario test_models test_sensors test_rigid)
t0=$(date +%s)

# Clang with libFuzzer? Link a trivial fuzz target to find out.
compiler=""
fuzz=OFF
probe="$(mktemp -d)"
trap 'rm -rf "$probe"' EXIT
if command -v clang++ >/dev/null 2>&1; then
  compiler=clang++
  printf 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }\n' >"$probe/p.cpp"
  if clang++ -fsanitize=fuzzer,address,undefined "$probe/p.cpp" -o "$probe/p" >/dev/null 2>&1; then
    fuzz=ON
  else
    echo "kosmodyn hardening: clang++ has no libFuzzer (Debian: libclang-rt-14-dev); the fuzz run is SKIPPED"
  fi
else
  compiler="${CXX:-c++}"
  echo "kosmodyn hardening: no clang++ (Debian: clang, libclang-rt-14-dev); sanitizer build with $compiler, the fuzz run is SKIPPED"
fi

# -O1: sanitizer builds are meant to be light on optimisation; line tables only (symbolised
# stack traces at a fraction of the cost of full debug info; gcc's equivalent is -g1).
flags="-O1 -gline-tables-only"
if [ "$compiler" != clang++ ]; then flags="-O1 -g1"; fi
echo "kosmodyn hardening: sanitizer build in $build/ ($compiler, ASan + UBSan, libFuzzer $fuzz)"
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER="$compiler" -DCMAKE_BUILD_TYPE=Debug \
  "-DCMAKE_CXX_FLAGS_DEBUG=$flags" -DKOSMODYN_SANITIZE=ON -DKOSMODYN_FUZZ=$fuzz \
  -DKOSMODYN_BUILD_TESTS=ON -DKOSMODYN_BUILD_BENCH=OFF -DKOSMODYN_BUILD_PYTHON=OFF >/dev/null
targets=()
for t in "${tests[@]}"; do targets+=(--target "$t"); done
if [ "$fuzz" = ON ]; then targets+=(--target fuzz_scenario_loader); fi
cmake --build "$build" -j "$jobs" "${targets[@]}"
t1=$(date +%s)
echo "kosmodyn hardening: sanitizer build took $((t1 - t0)) s"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
for t in "${tests[@]}"; do
  echo "kosmodyn hardening: $t under ASan + UBSan"
  "$build/tests/$t" --gtest_brief=1
done
t2=$(date +%s)
echo "kosmodyn hardening: sanitizer tests took $((t2 - t1)) s"

if [ "$fuzz" != ON ]; then
  echo "kosmodyn hardening: fuzzing SKIPPED (no clang++ with libFuzzer)"
  exit 0
fi
if [ "$fuzz_seconds" = "0" ]; then
  echo "kosmodyn hardening: fuzzing SKIPPED (KOSMODYN_FUZZ_SECONDS=0)"
  exit 0
fi
# New inputs go to $build/fuzz-corpus/ (the first corpus directory), never into the repository's
# seed corpus; a finding is written to $build/fuzz-artifacts/ and fails the stage.
mkdir -p "$build/fuzz-corpus" "$build/fuzz-artifacts"
echo "kosmodyn hardening: fuzzing the scenario loader for ${fuzz_seconds} s"
"$build/fuzz/fuzz_scenario_loader" -max_total_time="$fuzz_seconds" -rss_limit_mb=2048 -timeout=10 \
  -max_len=8192 -dict=fuzz/scenario.dict -print_final_stats=1 \
  -artifact_prefix="$build/fuzz-artifacts/" "$build/fuzz-corpus" fuzz/corpus 2>"$build/fuzz.log" || {
  tail -n 60 "$build/fuzz.log"
  echo "kosmodyn hardening: the fuzzer found an input the loader mishandles: $build/fuzz-artifacts/ (docs/hardening.md)"
  exit 1
}
grep -E '^(#[0-9]+[[:space:]]+DONE|stat::)' "$build/fuzz.log" || tail -n 5 "$build/fuzz.log"
t3=$(date +%s)
echo "kosmodyn hardening: fuzzing took $((t3 - t2)) s; the whole stage $((t3 - t0)) s"
