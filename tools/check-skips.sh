#!/usr/bin/env bash
# Fails when a test run skipped something that tests/allowed-skips.txt does not allow.
#
# Usage: tools/check-skips.sh BUILD_DIR WHERE
#   BUILD_DIR  a build folder whose last `ctest` run is to be checked (its
#              Testing/Temporary/LastTest.log holds every suite's output)
#   WHERE      the name of the run in the allowance list: default, asan, tsan, ...
#
# A skip is a Qt Test function that called QSKIP ("SKIP   : TestX::f(row) why") or a ctest test
# that ctest skipped or found disabled (Testing/Temporary/LastTestsDisabled.log). No suite sets SKIP_RETURN_CODE: a suite
# that cannot run at all fails. Each skip is allowed only by a line of
# tests/allowed-skips.txt naming the run (or *), the suite and the function (or *), with the
# reason. What is skipped is always printed, allowed or not, so a CI log shows it. Exit status:
# 0 when every skip is allowed, 1 otherwise, 2 on a usage error or a missing log.
set -euo pipefail
usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//' >&2; exit 2; }
[ $# -eq 2 ] || usage
build=$1 where=$2
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
log=$build/Testing/Temporary/LastTest.log
allow=$repo/tests/allowed-skips.txt
[ -s "$log" ] || { echo "check-skips: no test log at $log (run ctest in $build first)" >&2; exit 2; }
[ -r "$allow" ] || { echo "check-skips: no allowance list at $allow" >&2; exit 2; }

# Every skip in the log, one line each: SUITE<TAB>FUNCTION<TAB>what the suite said.
skips=$(awk '
  /^[0-9]+\/[0-9]+ Test: / { suite = $3; next }
  /^SKIP   : / {
    text = substr($0, 10)
    fn = text; sub(/\(.*$/, "", fn); sub(/^.*::/, "", fn)
    printf "%s\t%s\t%s\n", suite, fn, text; next }
' "$log")
disabled=$build/Testing/Temporary/LastTestsDisabled.log
if [ -s "$disabled" ]; then
  skips+=$'\n'$(sed 's/^[0-9]*://; s/$/\t*\tthe whole suite (ctest: skipped or disabled)/' "$disabled")
  skips=${skips#$'\n'}
fi

if [ -z "$skips" ]; then
  echo "check-skips ($where): no test skipped"
  exit 0
fi

unexpected=0 count=0
while IFS=$'\t' read -r suite fn text; do
  count=$((count + 1))
  # An allowance: WHERE SUITE FUNCTION REASON..., fields separated by blanks, # comments.
  reason=$(awk -v w="$where" -v s="$suite" -v f="$fn" '
    /^[[:space:]]*(#|$)/ { next }
    ($1 == w || $1 == "*") && $2 == s && ($3 == f || $3 == "*") {
      $1 = $2 = $3 = ""; sub(/^ +/, ""); print; exit }' "$allow")
  if [ -n "$reason" ]; then
    printf 'check-skips (%s): allowed: %s: %s\n    (allowed because: %s)\n' "$where" "$suite" "$text" "$reason"
  else
    printf 'check-skips (%s): NOT ALLOWED: %s: %s\n' "$where" "$suite" "$text" >&2
    unexpected=$((unexpected + 1))
  fi
done <<< "$skips"

if [ "$unexpected" -gt 0 ]; then
  printf 'check-skips (%s): %d of %d skips are not allowed by tests/allowed-skips.txt: install what they need (tools/install-deps.sh) or allow them there with the reason\n' \
    "$where" "$unexpected" "$count" >&2
  exit 1
fi
echo "check-skips ($where): $count skips, each allowed by tests/allowed-skips.txt"
