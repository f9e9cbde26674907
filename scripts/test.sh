#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite: the release build's tests, the same tests
# under AddressSanitizer + UBSan, and the libFuzzer harnesses for a bounded time (FUZZ_SECONDS each, default
# 45). `--quick` runs the release tests only. Incremental when run again.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=0
[ "${1:-}" = "--quick" ] && quick=1
fuzz_seconds="${FUZZ_SECONDS:-45}"

scripts/setup.sh

# ccache: paths relative to the checkout, so clones in other folders share the cache (~/.cache/ccache).
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1

# Each stage's time, printed at the end (and when a stage fails).
stage_names=()
stage_seconds=()
stage_started=$SECONDS
stage() {
  if [ ${#stage_names[@]} -gt 0 ]; then stage_seconds+=($((SECONDS - stage_started))); fi
  stage_names+=("$1")
  stage_started=$SECONDS
  echo "== $1"
}
report_times() {
  stage_seconds+=($((SECONDS - stage_started)))
  echo "== stage times"
  for i in "${!stage_names[@]}"; do printf '%6d s  %s\n' "${stage_seconds[$i]}" "${stage_names[$i]}"; done
  printf '%6d s  total\n' "$SECONDS"
}
trap report_times EXIT

stage "format check (.clang-format)"
if ! git ls-files -z '*.cpp' '*.hpp' | xargs -0 clang-format --dry-run --Werror; then
  echo "format: run \`git ls-files '*.cpp' '*.hpp' | xargs clang-format -i\` and commit the result"
  exit 1
fi

stage "release build"
cmake --preset release >/dev/null
cmake --build --preset release
stage "release tests"
ctest --preset release

[ "$quick" = 1 ] && exit 0

stage "AddressSanitizer + UBSan build"
cmake --preset asan >/dev/null
cmake --build --preset asan
stage "AddressSanitizer + UBSan tests"
ctest --preset asan

stage "fuzzing, ${fuzz_seconds} s per harness"
cmake --preset fuzz >/dev/null
harnesses=()
for source in fuzz/fuzz_*.cpp; do harnesses+=("$(basename "$source" .cpp)"); done
cmake --build --preset fuzz --target "${harnesses[@]}"  # only what the harnesses link, not the app
for name in "${harnesses[@]}"; do
  harness="build/fuzz/fuzz/$name"
  corpus="build/fuzz/corpus/$name"  # new inputs go here, never into the repository
  mkdir -p "$corpus"
  seeds=()
  for dir in fuzz/seeds/"${name#fuzz_}" tests/data/*; do [ -d "$dir" ] && seeds+=("$dir"); done
  options=()
  dict="fuzz/${name#fuzz_}.dict"
  [ -f "$dict" ] && options+=("-dict=$dict")
  log="build/fuzz/$name.log"
  if ! "$harness" -max_total_time="$fuzz_seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix=build/fuzz/ -print_final_stats=1 "${options[@]}" "$corpus" "${seeds[@]}" >"$log" 2>&1; then
    tail -n 60 "$log"
    echo "fuzz: $name found a failure (the input is saved as build/fuzz/crash-*, timeout-* or oom-*)"
    exit 1
  fi
  grep -E "stat::number_of_executed_units|DONE" "$log" | sed "s/^/$name: /"
done
echo "fuzzing passed"
