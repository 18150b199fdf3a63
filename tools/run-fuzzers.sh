#!/usr/bin/env bash
# Builds the libFuzzer targets (the `fuzz` preset, build-fuzz/) and runs each for a bounded time.
#
#   tools/run-fuzzers.sh [SECONDS]      (default 60 s per target)
#
# Each target works on a scratch corpus in build-fuzz/corpus/<target>/ (kept between runs, never
# in the source tree), seeded from its seed directories; new inputs it finds stay there. Prints
# the executions each target made; exits non-zero if any target found a crash, a leak, a timeout
# (an input slower than 10 s) or an out-of-memory (more than 2 GiB), with the artifact's path.
# Reproduce one with: build-fuzz/bin/<target> <artifact>
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
if ! [[ $seconds =~ ^[0-9]+$ ]] || [ "$seconds" -lt 1 ]; then
  echo "usage: $0 [SECONDS]   (seconds per target, default 60)" >&2
  exit 2
fi

# clang++ and its fuzzer runtime (Debian: clang, libclang-rt-14-dev), installed if missing and root.
missing=()
for p in clang libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "run-fuzzers: missing packages ${missing[*]} (apt-get install ${missing[*]})" >&2
    exit 2
  fi
  echo "Installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
fi

cmake --preset fuzz
cmake --build --preset fuzz

build=build-fuzz
# target:seed directories (colon-separated after the name)
targets=(
  "fuzz_scenario:resources/presets:tests/fuzz/corpus/scenario"
  "fuzz_csv:tests/fuzz/corpus/csv"
  "fuzz_lesson:resources/lessons:tests/fuzz/corpus/lesson"
  "fuzz_measured:tests/fuzz/corpus/measured"
)

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
failed=()
for entry in "${targets[@]}"; do
  IFS=: read -r -a parts <<< "$entry"
  target=${parts[0]}
  corpus=$build/corpus/$target
  artifacts=$build/artifacts/$target/
  log=$build/logs/$target.log
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
  # Seeds are read from their directories in place; libFuzzer writes new inputs to $corpus only.
  seeds=()
  for dir in "${parts[@]:1}"; do
    [ -d "$dir" ] && seeds+=("$dir")
  done
  echo "== $target: ${seconds} s (corpus $corpus, seeds ${seeds[*]:-none})"
  status=0
  "$build/bin/$target" "$corpus" "${seeds[@]}" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$artifacts" > "$log" 2>&1 || status=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  corpus_size=$(find "$corpus" -type f | wc -l)
  echo "   executions: ${execs:-?}, corpus: $corpus_size inputs, exit status $status, log $log"
  if [ "$status" -ne 0 ]; then
    grep -E '^(==[0-9]+==ERROR|SUMMARY|.*runtime error|fuzz_[a-z]+:|artifact_prefix|Test unit written to)' "$log" \
      | head -n 20 | sed 's/^/   /' || true
    written=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -n 1)
    echo "   FINDING in $target: ${written:-see $log}"
    failed+=("$target")
  fi
done

if [ ${#failed[@]} -gt 0 ]; then
  echo "run-fuzzers: findings in ${failed[*]}" >&2
  exit 1
fi
echo "run-fuzzers: no findings"
