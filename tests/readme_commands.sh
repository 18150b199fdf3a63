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
# Every ```python block runs too, whole, with PYTHON and the build tree's package
# (PYTHONPATH=PYTHON_DIR), in such a folder; it must exit 0. A block that reads HYDROSERVO_DASK
# gets the address of a real scheduler started here (`dask scheduler` and `dask worker` with two
# worker processes on 127.0.0.1, the commands the README shows for machines), stopped at the end.
# Without PYTHON (the module not built) the blocks are counted as skipped.
# Writes only into its temporary folder, removed at the end.
#   usage: readme_commands.sh SOURCE_DIR BIN_DIR [PYTHON PYTHON_DIR]
set -eu
src=$(cd "$1" && pwd) bin=$(cd "$2" && pwd) python=${3:-} pythondir=${4:-}
readme=$src/README.md

# Lines that are not run, as a prefix of the line and the reason.
skips='tools/install-deps.sh && cmake --preset default && cmake --build --preset default && build/bin/hydroservo|installs packages with apt-get, builds everything and starts the GUI (tools/check-fresh-machine.sh runs the build in a fresh Debian 12)
tools/install-deps.sh && cmake --preset default && cmake --build --preset default && ctest --preset default|installs packages with apt-get and builds and runs every suite, this one included (tools/check-fresh-machine.sh runs it in a fresh Debian 12)
build/bin/hydroservo --|the GUI (a window, not built by the asan preset; tst_install and the GUI suites run its command line offscreen)'

tmp=$(mktemp -d "${TMPDIR:-/tmp}/hydroservo-readme-test.XXXXXX")
daskpids=
trap '[ -z "$daskpids" ] || kill $daskpids 2>/dev/null; rm -rf "$tmp"' EXIT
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

# A checkout-like folder of its own, with the files the README tells the user to make first.
checkout() {
  mkdir -p "$1/build"
  ln -s "$bin" "$1/build/bin"
  for d in docs resources tools; do ln -s "$src/$d" "$1/$d"; done
  cp "$src/docs/examples/servo-si.json" "$1/mine.json"
  cp "$src/docs/examples/servo-si.json" "$1/run.json"
  cp "$src/docs/examples/servo-si-measured.csv" "$1/rig.csv"
  cp "$src/resources/lessons/01-stick-slip.json" "$1/my-lesson.json"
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
  work=$tmp/run$n
  checkout "$work"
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

# The python blocks, each a file.
awk -v dir="$tmp" '/^[[:space:]]*```python[[:space:]]*$/ { inside = 1; k++; next }
     /^[[:space:]]*```/ { inside = 0 }
     inside { print > (dir "/block" k ".py") }' "$readme"
for block in "$tmp"/block*.py; do
  [ -e "$block" ] || break
  name=${block##*/}
  if [ -z "$python" ]; then
    echo "--- skipped: python $name (the Python module is not built)"
    skipped=$((skipped + 1))
    continue
  fi
  if grep -q HYDROSERVO_DASK "$block" && [ -z "$daskpids" ]; then
    echo "--- dask scheduler and dask worker (2 processes) on 127.0.0.1"
    (cd "$tmp" && PYTHONPATH="$pythondir" exec dask scheduler --host 127.0.0.1 --port 0 --no-dashboard \
       --scheduler-file "$tmp/scheduler.json" > "$tmp/scheduler.log" 2>&1) &
    daskpids=$!
    PYTHONPATH="$pythondir" "$python" -c "
import sys, time, os
for _ in range(600):
    if os.path.exists(sys.argv[1]): break
    time.sleep(0.1)
" "$tmp/scheduler.json"
    (cd "$tmp" && PYTHONPATH="$pythondir" exec dask worker --scheduler-file "$tmp/scheduler.json" --nworkers 2 \
       --nthreads 1 --no-dashboard > "$tmp/worker.log" 2>&1) &
    daskpids="$daskpids $!"
    address=$(PYTHONPATH="$pythondir" "$python" -c "
import sys
from distributed import Client
with Client(scheduler_file=sys.argv[1], timeout=60) as c:
    c.wait_for_workers(2, timeout=120)
    print(c.scheduler.address)
" "$tmp/scheduler.json") || { cat "$tmp/scheduler.log" "$tmp/worker.log" >&2; echo "README test FAILED: no Dask cluster" >&2; exit 1; }
    export HYDROSERVO_DASK="$address"
  fi
  n=$((n + 1))
  work=$tmp/run$n
  checkout "$work"
  echo "--- python $name ($(head -n 1 "$block"))"
  start=$(date +%s)
  if (cd "$work" && PYTHONPATH="$pythondir" "$python" "$block" > "$tmp/out" 2> "$tmp/err"); then
    echo "    ok in $(( $(date +%s) - start )) s"
    ran=$((ran + 1))
  else
    status=$?
    echo "README test FAILED (exit status $status): python $name" >&2
    tail -n 20 "$tmp/err" >&2
    failed=$((failed + 1))
  fi
  rm -rf "$work"
done

echo "README commands: $ran run, $skipped skipped, $failed failed"
[ $failed = 0 ]
