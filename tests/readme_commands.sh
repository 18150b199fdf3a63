#!/bin/sh
# README test (CTest "tst_readme"): every command line in README.md's fenced ```sh blocks is either
# run here, headless, or skipped by the list below with its reason; a line that is neither fails,
# so the README cannot name a command that nobody runs.
#
# Each command runs verbatim (through sh -c, so a pipe stays a pipe) in a fresh temporary folder
# that looks like a checkout: build/bin is the build's bin folder, docs/, resources/ and tools/ are
# the source tree's (read-only), and the files the README tells the user to make or export first
# are there (mine.json, and run.json for the GUI's exported scenario, from
# docs/examples/servo-si.json; rig.csv from its measurement; my-lesson.json from the first shipped
# lesson). A bare `hydroservo-cli` is found on PATH (the build's bin folder).
# A command must exit 0, and every output it names (--csv, --summary, --save-scenario FILE, --out
# DIR, and ./hydroservo.csv for a plain run without --csv) must exist and not be empty afterwards.
# Writes only into its temporary folder, removed at the end.
#   usage: readme_commands.sh SOURCE_DIR BIN_DIR
set -eu
src=$(cd "$1" && pwd) bin=$(cd "$2" && pwd)
readme=$src/README.md

# Lines that are not run, as a prefix of the line and the reason.
skips='tools/install-deps.sh && cmake --preset default && cmake --build --preset default && build/bin/hydroservo|installs packages with apt-get, builds everything and starts the GUI (tools/check-fresh-machine.sh runs the build in a fresh Debian 12)
tools/install-deps.sh && cmake --preset default && cmake --build --preset default && ctest --preset default|installs packages with apt-get and builds and runs every suite, this one included (tools/check-fresh-machine.sh runs it in a fresh Debian 12)
build/bin/hydroservo --|the GUI (a window, not built by the asan preset; tst_install and the GUI suites run its command line offscreen)'

tmp=$(mktemp -d "${TMPDIR:-/tmp}/hydroservo-readme-test.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
trap 'exit 1' INT TERM HUP
export PATH="$bin:$PATH" QT_QPA_PLATFORM=offscreen HOME="$tmp/home" XDG_RUNTIME_DIR="$tmp/home/run"
mkdir -p "$tmp/home/run" && chmod 700 "$tmp/home/run"

# The lines of the sh blocks (a fence may be indented, inside a list item).
awk '/^[[:space:]]*```sh[[:space:]]*$/ { inside = 1; next }
     /^[[:space:]]*```/ { inside = 0 }
     inside { sub(/^[[:space:]]+/, ""); if ($0 != "" && substr($0, 1, 1) != "#") print }' "$readme" > "$tmp/commands"
[ -s "$tmp/commands" ] || { echo "README test FAILED: no command in the sh blocks of $readme" >&2; exit 1; }

# The outputs a command names, one a line: the files and folders to find afterwards.
outputs() {
  # shellcheck disable=SC2086
  set -f; set -- $1; set +f
  plain=1 csv=0
  [ "${2:-}" = sweep ] || [ "${2:-}" = freqresp ] || [ "${2:-}" = fit ] || [ "${2:-}" = figures ] ||
    [ "${2:-}" = animate ] || [ "${2:-}" = lesson ] && plain=0
  while [ $# -gt 0 ]; do
    case $1 in
      --csv|--summary|--save-scenario|--out)
        [ "$1" = --csv ] && csv=1
        case ${2:-} in -|/dev/*|'') ;; *) echo "$2" ;; esac
        shift ;;
      '|') break ;;
    esac
    shift
  done
  [ $plain = 1 ] && [ $csv = 0 ] && echo hydroservo.csv
  return 0
}

ran=0 skipped=0 failed=0 n=0
while IFS= read -r line; do
  n=$((n + 1))
  reason=$(printf '%s\n' "$skips" | while IFS='|' read -r prefix why; do
    case $line in "$prefix"*) printf '%s' "$why"; break ;; esac
  done)
  if [ -n "$reason" ]; then
    echo "--- skipped: $line"
    echo "    ($reason)"
    skipped=$((skipped + 1))
    continue
  fi
  case $line in
    build/bin/hydroservo-cli*|hydroservo-cli*|tools/*) ;;
    *) echo "README test FAILED: neither run nor skipped (add it to the list in $0 with a reason): $line" >&2
       failed=$((failed + 1)); continue ;;
  esac
  # A checkout-like folder of its own.
  work=$tmp/run$n
  mkdir -p "$work/build"
  ln -s "$bin" "$work/build/bin"
  for d in docs resources tools; do ln -s "$src/$d" "$work/$d"; done
  cp "$src/docs/examples/servo-si.json" "$work/mine.json"
  cp "$src/docs/examples/servo-si.json" "$work/run.json"
  cp "$src/docs/examples/servo-si-measured.csv" "$work/rig.csv"
  cp "$src/resources/lessons/01-stick-slip.json" "$work/my-lesson.json"
  echo "--- $line"
  start=$(date +%s)
  if (cd "$work" && sh -c "$line" > "$tmp/out" 2> "$tmp/err"); then
    missing=
    for f in $(outputs "$line"); do
      if [ -d "$work/$f" ]; then
        [ -n "$(ls -A "$work/$f")" ] || missing="$missing $f (an empty folder)"
      elif [ ! -s "$work/$f" ]; then
        missing="$missing $f"
      fi
    done
    if [ -n "$missing" ]; then
      echo "README test FAILED: no output$missing after: $line" >&2
      failed=$((failed + 1))
    else
      echo "    ok in $(( $(date +%s) - start )) s"
      ran=$((ran + 1))
    fi
  else
    status=$?
    echo "README test FAILED (exit status $status): $line" >&2
    tail -n 20 "$tmp/err" >&2
    failed=$((failed + 1))
  fi
  rm -rf "$work"
done < "$tmp/commands"

echo "README commands: $ran run, $skipped skipped, $failed failed"
[ $failed = 0 ]
